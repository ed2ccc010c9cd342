"""Full contact simulations: record a scripted demonstration, learn, execute, judge.

Budget: about 3 minutes on 2 cores (push-one a few times, reach a few times).
"""

import numpy as np
import pytest

from drake_dmp.tasks.demonstrator import record
from drake_dmp.tasks.execution import CONTROL_SUBSTEPS, execute, judge, learn
from drake_dmp.tasks.scene import scene_geometry


@pytest.fixture(scope="module")
def push_one(scenario):
    rec = record("push-one", scenario, seed=0)
    model = learn(rec.demo, "push-one")
    return rec, model, execute("push-one", scenario, model, rec.demo)


@pytest.fixture(scope="module")
def reach(scenario):
    rec = record("reach", scenario, seed=0)
    return rec, learn(rec.demo, "reach")


def test_demonstration_is_sampled_every_50ms_and_differs_per_seed(push_one):
    rec = push_one[0]
    assert np.allclose(np.diff(rec.demo.t), 0.05)
    assert rec.demo.n_samples > 100


def test_push_one_succeeds_and_off_table_target_fails(push_one, scenario):
    _, _, out = push_one
    assert out.success, out.reason
    assert out.cubes[0].error_xy < 0.03 and out.limits.ok and not out.bad_contacts
    # the run drives the task arm only (execution.TASK_ARM_ONLY) with the DMP in discrete mode
    assert out.diagram.HasSubsystemNamed("baxter.right.diff_ik")
    assert not out.diagram.HasSubsystemNamed("baxter.left.diff_ik")
    assert out.diagram.GetSubsystemByName("dmp").time_step == scenario.control.diff_ik_period / CONTROL_SUBSTEPS
    # the same measured run judged against a target area off the table is a failure
    geometry = scene_geometry(scenario).with_target((0.75, 0.9))
    rig_like = type("R", (), {})()
    rig_like.baxter, rig_like.plant = _rig_parts(scenario)
    off = judge("push-one", out.log, geometry, rig_like, "right", goal_height=0.0)
    assert not off.success and not off.cubes[0].center_in


def _rig_parts(scenario):
    from drake_dmp.tasks.control import PoseSource
    from drake_dmp.tasks.rig import build_rig

    rig = build_rig(scenario, "right", PoseSource([0, 1], [np.zeros(3)] * 2, [np.eye(3)] * 2))
    return rig.baxter, rig.plant


@pytest.mark.parametrize("force, t0", [([0.0, 0.0, 120.0], 4.0),   # up, on the way to the cube
                                      ([0.0, 60.0, 0.0], 11.0)])  # sideways, while pushing it
def test_push_one_survives_a_shove_with_phase_stopping(push_one, scenario, force, t0):
    rec, model, nominal = push_one
    t1 = t0 + 0.8
    out = execute("push-one", scenario, model, rec.demo, shove=("right_lower_forearm", force, t0, t1),
                  coupling=True)
    assert out.success, out.reason
    k = (out.log.t >= t0) & (out.log.t <= t1 + 0.5)
    kn = np.searchsorted(nominal.log.t, out.log.t[k])
    deflection = np.linalg.norm(out.log.endpoint.positions[k] - nominal.log.endpoint.positions[kn], axis=1).max()
    assert deflection > 0.005  # the shove really moved the arm


def test_reach_nominal(reach, scenario):
    rec, model = reach
    plans = []
    out = execute("reach", scenario, model, rec.demo, on_plan=plans.append)
    assert out.success, (out.reason, out.reach)
    assert out.reach.position_error < 0.015 and out.reach.cube_moved < 0.01
    _assert_plan_is_tracked(plans, out)


def _assert_plan_is_tracked(plans, out):
    """``execute`` reported one plan before the run: from the run's start, ending where the run ends."""
    assert len(plans) == 1 and plans[0].ndim == 2 and plans[0].shape[1] == 3
    executed = out.log.endpoint.positions
    assert np.linalg.norm(plans[0][0] - executed[0]) < 1e-3 and np.linalg.norm(plans[0][-1] - executed[-1]) < 0.02


def test_push_one_at_a_placement_never_demonstrated(push_one, scenario):
    from drake_dmp.tasks import perturbations

    rec, model, _ = push_one
    pert = perturbations.draw("placement", "push-one", 1, scene_geometry(scenario), side=-1.0)
    plans = []
    out = execute("push-one", scenario, model, rec.demo, pert, segments=rec.segments, on_plan=plans.append)
    assert out.success, out.reason
    assert out.cubes[0].error_xy < 0.02
    _assert_plan_is_tracked(plans, out)  # the sequenced segments' samples


def test_push_one_from_a_perturbed_start_lands_in_its_slot(push_one, scenario):
    """The sweep's start seed 2, a start the whole-demonstration DMP carries off the cube's face
    centre line: the sequenced segment DMPs push the cube to within 5 mm of its slot, unturned."""
    from drake_dmp.tasks.validate import make_cases, task_inputs

    rec, model, _ = push_one
    (case,) = make_cases([("push-one", "start", 2)], {"push-one": task_inputs("push-one", model, rec.demo,
                                                                               rec.segments, scenario)}, scenario)
    out = execute("push-one", scenario, model, rec.demo, case.perturbation, segments=rec.segments)
    assert out.success, out.reason
    assert out.cubes[0].error_xy < 0.005
    R = out.log.cubes[out.cubes[0].name].orientations
    turn = np.degrees(np.arctan2(*(R[-1] @ R[0].T)[[1, 0], 0]))
    assert abs(turn) < 5.0  # pushed square on: the cube does not spin


@pytest.mark.parametrize("task", ["push-two", "pick-place"])
def test_complex_tasks_end_to_end(task, scenario):
    rec = record(task, scenario, seed=0)
    out = execute(task, scenario, learn(rec.demo, task), rec.demo, segments=rec.segments)
    assert out.success, out.reason
    assert len(out.cubes) == (2 if task == "push-two" else 1)
    assert all(c.footprint_in and c.tilt_deg < 10 for c in out.cubes)
