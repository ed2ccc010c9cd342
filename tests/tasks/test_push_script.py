"""The push script's geometry: where the operator stops on a push, and where the tool comes down."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from drake_dmp.errors import ParameterError
from drake_dmp.station.geometry import footprint_xy, yaw_rotation
from drake_dmp.tasks.geometry import Rect, SceneGeometry
from drake_dmp.tasks.operator import OperatorConfig, Waypoint, drive
from drake_dmp.tasks.specs import (
    DESCENT_MARGIN,
    PUSH_TOL,
    PUSHER_HALF,
    Tool,
    cube_slots,
    polygon_distance,
    task_waypoints,
    tool_down,
)

#: push-two's demonstrated scene: the second cube moved onto the target's side (``task_scene``).
GEOM = SceneGeometry(table_top_z=0.78, table=Rect((0.7, 0.0), (0.3, 0.6)), cube_size=(0.045, 0.028, 0.045),
                     cubes_xy=((0.60, -0.05), (0.65, -0.1)), target=Rect((0.8, -0.35), (0.075, 0.075)))
RIGHT = Tool(pusher_half=PUSHER_HALF["right"], preferred_yaw=0.75 * np.pi)


def _tool_footprint(wp, tool):
    return footprint_xy(wp.p, np.asarray(wp.R), (2 * tool.pusher_half, 2 * tool.finger_span, 0.0))


def _cube_footprint(xy, geometry):
    return footprint_xy(xy, np.eye(3), geometry.cube_size)


def test_operator_stops_within_a_waypoints_own_tolerance():
    wps = task_waypoints("push-one", GEOM, RIGHT)
    sig = drive([0.47, -0.47, 1.0], tool_down(0.75 * np.pi), wps, seed=3)
    pushes = [k for k, w in enumerate(wps) if w.label.startswith("push")]
    assert pushes and all(wps[k].tol == PUSH_TOL < OperatorConfig().reach_tol for k in pushes)
    for k in pushes:
        first_pause = np.flatnonzero(sig.waypoint == k)[-1]  # the operator holds still while pausing
        assert np.linalg.norm(sig.p[first_pause] - wps[k].p) < PUSH_TOL


def test_waypoint_tolerance_must_be_positive():
    with pytest.raises(ParameterError, match="waypoint.tol"):
        Waypoint((0.0, 0.0, 0.0), tuple(map(tuple, np.eye(3))), tol=0.0)


def test_push_two_descents_keep_their_margin_from_the_other_cube():
    """Each descent (``behind`` waypoint) keeps the tool's footprint ``DESCENT_MARGIN`` from the
    other cube, where it stands then (unmoved, or already in its slot)."""
    slots = cube_slots("push-two", GEOM)
    wps = task_waypoints("push-two", GEOM, RIGHT)
    first, second = list(slots)
    per_cube = {first: wps[: len(wps) // 2], second: wps[len(wps) // 2:]}
    standing = {first: np.asarray(GEOM.cubes_xy[second]), second: slots[first]}
    for cube, legs in per_cube.items():
        for wp in (w for w in legs if w.label.startswith("behind")):
            gap = polygon_distance(_tool_footprint(wp, RIGHT), _cube_footprint(standing[cube], GEOM))
            assert gap >= DESCENT_MARGIN - 1e-9, (cube, wp.label, gap)


def test_descents_far_from_other_cubes_keep_the_plain_clearance():
    far = GEOM.with_cubes([(0.65, 0.10), (0.65, -0.10)])  # the shipped scene: the other cube 20 cm away
    wps = task_waypoints("push-one", far, RIGHT)
    behind = [w for w in wps if w.label.startswith("behind")]
    push = [w for w in wps if w.label.startswith("push")]
    for b, p, k in zip(behind, push, (1, 0)):
        # the leg's length = the cube's displacement along it + 3 cm of clearance
        expected = abs(cube_slots("push-one", far)[1][k] - far.cubes_xy[1][k]) + 0.03
        assert np.linalg.norm(np.subtract(p.p, b.p)) == pytest.approx(expected, abs=1e-9)


@given(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2), st.floats(-np.pi, np.pi))
def test_polygon_distance_of_rectangles(dx, dy, yaw):
    a = footprint_xy([0.0, 0.0], np.eye(3), (0.04, 0.02, 0.0))
    b = footprint_xy([dx, dy], yaw_rotation(np.degrees(yaw)), (0.02, 0.02, 0.0))
    d = polygon_distance(a, b)
    assert d == pytest.approx(polygon_distance(b, a), abs=1e-12)
    centre = np.hypot(dx, dy)
    assert max(0.0, centre - np.hypot(0.02, 0.01) - np.hypot(0.01, 0.01)) - 1e-12 <= d <= centre + 1e-12
    if abs(dx) > 0.02 + np.sqrt(2) * 0.01:  # separated along x whatever b's yaw
        assert d > 0.0
    if abs(dx) < 0.02 and abs(dy) < 0.01:   # b's centre inside a
        assert d == 0.0
