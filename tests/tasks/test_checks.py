"""Pure checks of the task layer: success measures, operator signal, perturbation sets."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from drake_dmp.errors import ParameterError
from drake_dmp.tasks import perturbations, success
from drake_dmp.tasks.geometry import Rect, SceneGeometry
from drake_dmp.tasks.operator import OperatorConfig, Waypoint, drive
from drake_dmp.tasks.specs import Tool, cube_slots, target_slots, task_waypoints, tool_down

GEOM = SceneGeometry(table_top_z=0.78, table=Rect((0.75, 0.0), (0.3, 0.6)), cube_size=(0.045, 0.028, 0.045),
                     cubes_xy=((0.65, 0.1), (0.65, -0.1)), target=Rect((0.8, -0.35), (0.075, 0.075)))

#: A free travel over GEOM's table for the obstacle set (a demonstration's, in the sweeps).
PATH = np.linspace([0.47, -0.45, 0.90], [0.65, -0.10, 0.90], 50)


def _rz(yaw):
    return Rotation.from_euler("ZYX", np.array([yaw, 0.0, 0.0])).as_matrix()


@given(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05), st.floats(-np.pi, np.pi))
def test_cube_inside_target_iff_footprint_inside(dx, dy, yaw):
    p = np.array([0.8 + dx, -0.35 + dy, GEOM.cube_center_z])
    c = success.check_cube("c", p, _rz(yaw), GEOM)
    corners = success.footprint_xy(p, _rz(yaw), GEOM.cube_size)
    assert c.footprint_in == bool(np.all(np.abs(corners - [0.8, -0.35]) <= 0.075))
    assert c.ok == c.footprint_in  # upright, resting: only the footprint decides
    assert c.error_xy == pytest.approx(np.hypot(dx, dy))


def test_cube_error_is_measured_from_its_slot():
    slot = (0.8, -0.38)
    p = np.array([0.805, -0.38, GEOM.cube_center_z])
    c = success.check_cube("c", p, np.eye(3), GEOM, slot_xy=slot)
    assert c.error_xy == pytest.approx(0.005) and c.error == pytest.approx(0.005)
    assert c.slot_xy == slot and c.center_error_xy == pytest.approx(np.hypot(0.005, 0.03))
    assert success.check_cube("c", p, np.eye(3), GEOM).error_xy == pytest.approx(c.center_error_xy)


def test_each_moved_cube_has_its_own_slot_in_the_order_pushed():
    slots = cube_slots("push-two", GEOM)
    assert list(slots) == [1, 0]  # blue (nearest the target) first
    assert np.allclose(list(slots.values()), target_slots(GEOM, 2))
    a, b = slots.values()
    assert np.linalg.norm(a - b) > GEOM.cube_size[1]  # side by side, not on top of each other
    assert np.allclose(cube_slots("push-one", GEOM)[1], GEOM.target.center_xy)
    assert cube_slots("reach", GEOM) == {}


def test_tilted_lifted_or_fallen_cube_fails():
    p = np.array([0.8, -0.35, GEOM.cube_center_z])
    tilted = Rotation.from_euler("ZYX", np.array([0.0, np.radians(12), 0.0])).as_matrix()
    assert success.check_cube("c", p, tilted, GEOM).tilt_deg == pytest.approx(12)
    assert not success.check_cube("c", p, tilted, GEOM).ok
    assert success.check_cube("c", p, tilted, GEOM).failure == "tilted 12 deg"
    assert success.check_cube("c", p, np.eye(3), GEOM).failure == ""
    assert not success.check_cube("c", p + [0, 0, 0.05], np.eye(3), GEOM).on_table
    off = np.array([0.8, -0.35, 0.02])  # on the floor below the target
    assert not success.check_cube("c", off, np.eye(3), GEOM).ok


def test_joint_limits_and_contacts():
    q = np.array([[0.0, 0.5], [0.2, 1.2]])
    bad = success.check_joint_limits(q, [-1, -1], [1, 1], names=["a", "b"])
    assert not bad.ok and bad.worst_joint == "b" and bad.worst_violation == pytest.approx(0.2)
    assert success.check_joint_limits(q, [-1, -1], [1, 2]).ok
    pairs = [("table", "left_finger"), ("left_wrist", "table"), ("red", "table")]
    assert success.forbidden_contacts(pairs, ["left_finger", "left_wrist"], ["left_finger"], ["table"]) == [
        ("left_wrist", "table")]


def test_reach_check_measures_pose():
    p_C = GEOM.cube_p(0)
    X = np.eye(4)
    X[:3, :3] = tool_down(np.pi / 2)  # a quarter turn is as good as none for a box
    X[:3, 3] = p_C + [0.0, 0.0, 0.01]
    ok = success.check_reach(X, p_C, 0.0, p_C, GEOM, height=0.01)
    assert ok.ok and ok.position_error < 1e-9 and ok.yaw_error_deg < 1e-6
    X[:3, :3] = tool_down(np.radians(30))
    assert not success.check_reach(X, p_C, 0.0, p_C, GEOM, height=0.01).ok
    X[:3, :3] = tool_down(0.0)
    assert not success.check_reach(X, p_C, 0.0, p_C + [0.02, 0, 0], GEOM, height=0.01).ok


def test_operator_reaches_waypoints_and_differs_per_seed():
    R = tool_down(0.0)
    wps = task_waypoints("push-one", GEOM, Tool())
    a = drive([0.6, 0.3, 1.0], R, wps, seed=1)
    b = drive([0.6, 0.3, 1.0], R, wps, seed=2)
    again = drive([0.6, 0.3, 1.0], R, wps, seed=1)
    assert np.allclose(a.p, again.p)
    assert a.p.shape != b.p.shape or not np.allclose(a.p, b.p)
    assert np.allclose(np.diff(a.t), OperatorConfig().dt)
    assert np.linalg.norm(a.p[-1] - wps[-1].p) < OperatorConfig().reach_tol
    steps = np.linalg.norm(np.diff(a.p, axis=0), axis=1)
    assert steps.max() > 1.5 * np.median(steps)  # visible jitter and spikes, not a clean line
    assert np.allclose(np.einsum("tij,tkj->tik", a.R, a.R), np.eye(3), atol=1e-9)


def test_operator_times_out_with_typed_error():
    wp = Waypoint((5.0, 0.0, 0.0), tuple(map(tuple, np.eye(3))))
    with pytest.raises(ParameterError, match="max_time"):
        drive([0, 0, 0], np.eye(3), [wp], seed=0, config=OperatorConfig(max_time=1.0))


@pytest.mark.parametrize("task", ["reach", "push-one", "push-two", "pick-place"])
def test_perturbation_sets_are_seeded_and_bounded(task):
    for name in perturbations.TASK_SETS[task]:
        for seed in range(4):
            a = perturbations.draw(name, task, seed, GEOM, euler_range_deg=(0.5, 0.5, 40), path=PATH)
            assert a == perturbations.draw(name, task, seed, GEOM, euler_range_deg=(0.5, 0.5, 40), path=PATH)
            off = np.array(a.start_offset)
            assert np.all(np.abs(off[:3]) <= 0.5 * np.array(GEOM.cube_size) + 1e-12)
            assert np.all(np.abs(np.degrees(off[3:])) <= [30, 30, 5])
            for xy in a.cubes_xy + ((a.target_xy,) if a.target_xy else ()):
                assert GEOM.table.contains(xy)
    with pytest.raises(ParameterError, match="set"):
        perturbations.draw("corners", "push-one", 0, GEOM)


@settings(max_examples=40, deadline=None)
@given(st.floats(-3.1, 3.1), st.floats(-1.4, 1.4), st.floats(-3.1, 3.1), st.floats(-0.3, 0.3))
def test_figure_euler_angles_of_the_dmp_start_on_the_demonstrations_branch(a, b, g, dg):
    from drake_dmp.dmp.trajectory import PoseTrajectory
    from drake_dmp.reports.task_figures import euler

    def motion(gammas):
        R = np.array([Rotation.from_euler("ZYX", [a, b, x]).as_matrix() for x in gammas])
        return PoseTrajectory(np.arange(len(gammas), dtype=float), np.zeros((len(gammas), 3)), R)

    demo = motion([np.pi - 1e-6 if g > 0 else -np.pi + 1e-6, g])   # starts at +-180 deg
    dmp = motion([g + dg, g])
    e_demo, e_dmp = euler(demo), euler(dmp, like=demo)
    assert np.all(np.abs(e_dmp[0] - e_demo[0]) <= 180.0 + 1e-6)
    shift = e_dmp - euler(dmp)          # a whole multiple of 360 deg, the same for every sample
    assert np.allclose(shift, shift[0]) and np.allclose(np.round(shift / 360.0) * 360.0, shift)


def test_a_push_leg_that_vanishes_in_a_new_scene_is_kept_when_asked():
    """A cube already on the target's line along one axis needs one leg; ``min_leg=0`` keeps both
    (the sequenced execution maps the demonstration's segments onto them: placement seed 0)."""
    from drake_dmp.tasks.specs import task_cubes

    k = task_cubes("push-one", GEOM)[0]
    aligned = GEOM.with_cubes([(0.8, xy[1]) if i == k else xy for i, xy in enumerate(GEOM.cubes_xy)])
    one_leg = task_waypoints("push-one", aligned, Tool())
    both = task_waypoints("push-one", aligned, Tool(), min_leg=0.0)
    assert len(one_leg) == 5 and len(both) == 10 == len(task_waypoints("push-one", GEOM, Tool()))
    assert all(np.all(np.isfinite(w.p)) and np.allclose(np.array(w.R) @ np.array(w.R).T, np.eye(3)) for w in both)
    short = [w for w in both if w.label.endswith(" 0")]  # the x leg, of zero length: a push of 0 mm
    assert np.linalg.norm(np.subtract(short[2].p, short[1].p)) == pytest.approx(0.03, abs=1e-9)  # just the clearance
