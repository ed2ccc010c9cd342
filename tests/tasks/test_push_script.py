"""The push script's geometry: where the operator stops on a push, and where the tool comes down."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_dmp.errors import ParameterError
from drake_dmp.station.geometry import footprint_xy, yaw_rotation
from drake_dmp.tasks.geometry import Rect, SceneGeometry, StandingObstacle
from drake_dmp.tasks.operator import OperatorConfig, Waypoint, drive
from drake_dmp.tasks.specs import (
    DESCENT_MARGIN,
    HAND_MARGIN,
    OVER_MARGIN,
    PUSH_TOL,
    PUSHER_HALF,
    Tool,
    cube_slots,
    hand_room,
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
    sig = drive([0.52, -0.49, 0.88], tool_down(0.75 * np.pi), wps, seed=3)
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


#: push-one's default scene: one cube at (0.65, -0.1), the target area at (0.8, -0.35).
ONE = SceneGeometry(table_top_z=0.78, table=Rect((0.7, 0.0), (0.3, 0.6)), cube_size=(0.045, 0.028, 0.045),
                    cubes_xy=((0.65, -0.1),), target=Rect((0.8, -0.35), (0.075, 0.075)))


def _box(xy, size):
    """A StandingObstacle box of extents ``size`` at ``xy`` (as ``scene_geometry`` reads one)."""
    return StandingObstacle(tuple(map(tuple, footprint_xy(xy, np.eye(3), size))), float(size[2]))


def _legs(wps):
    return [w.label.split()[1] for w in wps if w.label.startswith("push")]


def test_the_scene_reads_its_obstacles_footprints_and_heights():
    from drake_dmp.station.scenario import ObstacleConfig, apply_overrides, load_scenario, obstacle_overrides
    from drake_dmp.tasks.scene import scene_geometry

    scenario = load_scenario("default")
    boxes = [ObstacleConfig(name="b", shape="box", size=[0.06, 0.04, 0.15], xy=[0.5, -0.3], yaw_deg=90.0),
             ObstacleConfig(name="c", shape="cylinder", size=[0.03, 0.12], xy=[0.45, 0.2])]
    geometry = scene_geometry(apply_overrides(scenario, obstacle_overrides(scenario, boxes)))
    box, cylinder = geometry.obstacles
    np.testing.assert_allclose(np.ptp(np.asarray(box.footprint), axis=0), [0.04, 0.06], atol=1e-12)  # turned
    assert box.height == 0.15 and cylinder.height == 0.12
    r = np.linalg.norm(np.asarray(cylinder.footprint) - [0.45, 0.2], axis=1)
    assert r.min() >= 0.03 - 1e-12 and r.max() < 0.031  # the polygon holds the disc
    assert scene_geometry(scenario).obstacles == ()


@settings(max_examples=30, deadline=None)
@given(dx=st.floats(-0.03, 0.03), dy=st.floats(-0.03, 0.03), height=st.floats(0.15, 0.20))
def test_a_tall_box_by_the_default_descent_turns_the_legs_round(dx, dy, height):
    """A box taller than the hand's lower end, a few cm from where the shoulder's order comes down
    for its second leg (where the obstacle set puts it), makes the other order the script's: its
    low work keeps the hand clear of the box."""
    default = task_waypoints("push-one", ONE, RIGHT)
    behind = [w for w in default if w.label.startswith("behind")][-1]
    box = _box(np.add(behind.p[:2], [-0.06 + dx, dy]), (0.06, 0.06, height))
    geometry = dataclasses.replace(ONE, obstacles=(box,))
    assert hand_room(default, geometry, RIGHT) < HAND_MARGIN  # the hand would hit it there
    turned = task_waypoints("push-one", geometry, RIGHT)
    assert _legs(turned) == _legs(default)[::-1]
    assert hand_room(turned, geometry, RIGHT) >= HAND_MARGIN
    # every travel waypoint passes OVER_MARGIN over the box; the pushes stay at the table
    for w in turned:
        kind = w.label.split()[0]
        if kind in ("above", "lift"):
            assert w.p[2] >= ONE.table_top_z + height + OVER_MARGIN - 1e-9
        else:
            assert w.p[2] == pytest.approx(min(v.p[2] for v in default))


def test_a_low_box_or_none_keeps_the_shoulders_order_and_height():
    default = task_waypoints("push-one", ONE, RIGHT)
    behind = [w for w in default if w.label.startswith("behind")][-1]
    low = dataclasses.replace(ONE, obstacles=(_box(np.add(behind.p[:2], [-0.06, 0.0]), (0.06, 0.06, 0.08)),))
    assert task_waypoints("push-one", low, RIGHT) == default  # under the hand and the 10 cm lift
    assert hand_room(default, ONE, RIGHT) == np.inf


@pytest.mark.parametrize("task", ["reach", "push-one", "push-two", "pick-place"])
@pytest.mark.parametrize("z", [0.80, 1.50])
def test_a_script_with_a_start_rises_straight_up_from_it_first(task, z):
    plain = task_waypoints(task, GEOM, RIGHT)
    wps = task_waypoints(task, GEOM, dataclasses.replace(RIGHT, start=(0.52, -0.49, z)))
    assert wps[0].label == "rise" and wps[1:] == plain
    assert wps[0].p == (0.52, -0.49, max(z, plain[0].p[2]))
    assert np.allclose(wps[0].R, tool_down(RIGHT.preferred_yaw))  # no turn on the way up
