"""The task execution's DMP in the thesis's discrete mode, two steps per diff-IK period.

Budget: a few seconds (no contact simulation: the execution's Diagram is simulated on its own).
"""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.errors import ParameterError
from drake_dmp.station.scenario import load_scenario
from drake_dmp.systems.simulate import simulate_dmp
from drake_dmp.tasks.execution import CONTROL_SUBSTEPS, MAX_STEP_RATIO, command_dmp, dmp_step, learn


def _demo(duration: float) -> Demonstration:
    """The thesis's nonlinear position and Euler orientation demos stretched to ``duration``."""
    p = thesis_demo("nonlinear", n_samples=int(20 * duration) + 1, duration=duration)
    o = thesis_demo("euler_nonlinear", n_samples=int(20 * duration) + 1, duration=duration)
    o = Demonstration.from_euler_zyx(o.t, angles=0.3 * o.euler_zyx)  # turns below a half turn
    return Demonstration(p.t, p.positions * 0.1 + [0.7, -0.2, 0.9], o.orientations, p.position_columns)


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("default")


def test_task_dmp_is_the_thesis_update_at_its_step(scenario):
    model = learn(_demo(10.0), "reach")
    dt = scenario.control.diff_ik_period / CONTROL_SUBSTEPS
    X0 = RigidTransform(RotationMatrix(Rotation.from_rotvec([0.05, -0.1, 0.08]).as_matrix() @ model.orientation.start),
                        model.translation.start + [0.02, -0.03, 0.01])
    goal = model.translation.goal + [0.03, 0.02, -0.01]
    R_goal = Rotation.from_rotvec([0.0, 0.1, -0.05]).as_matrix() @ model.orientation.goal
    command = command_dmp(model, X0, goal, R_goal, scenario)
    assert command.time_step == dt
    samples = round(model.duration / dt) + 1
    stats = {}
    traj = simulate_dmp(command, samples=samples, integrator="thesis", stats=stats)
    ref = model.rollout(start=X0.translation(), goal=goal, start_orientation=X0.rotation().matrix(),
                        goal_orientation=R_goal, samples=samples, method="thesis")
    assert stats["derivative_evaluations"] == 0
    # the same formulas to rounding: the numpy rollout evaluates all samples' forcing at once (on
    # the band of basis.weighted_mean), the Diagram one phase at a time; 2 000 steps accumulate it
    np.testing.assert_allclose(traj.positions, ref.positions, rtol=0, atol=1e-10)
    np.testing.assert_allclose(traj.orientations, ref.orientations, rtol=0, atol=1e-10)
    # and the thesis step stays within 1 mm of the continuous rollout (first order)
    exact = model.rollout(start=X0.translation(), goal=goal, start_orientation=X0.rotation().matrix(),
                          goal_orientation=R_goal, samples=samples)
    assert np.abs(traj.positions - exact.positions).max() < 1e-3


def test_step_mode_choice_and_fallback_for_short_demonstrations(scenario):
    long, short = learn(_demo(10.0), "reach"), learn(_demo(0.4), "reach")
    assert dmp_step(long, scenario) == scenario.control.diff_ik_period / CONTROL_SUBSTEPS
    assert dmp_step(long, scenario, None) is None
    assert dmp_step(long, scenario, 0.002) == 0.002
    # 0.4 s: tau = 0.08 s, alpha_y_dot dt / tau = 1.6 > MAX_STEP_RATIO (at the edge of divergence)
    assert 25.0 * dmp_step(long, scenario) / short.tau() > MAX_STEP_RATIO
    assert dmp_step(short, scenario) is None
    assert command_dmp(short, RigidTransform(), short.translation.goal, short.orientation.goal, scenario).time_step is None
    with pytest.raises(ParameterError, match="dmp_time_step"):
        dmp_step(long, scenario, -0.01)
    for bad in ("Control", "fast", [0.01]):  # not the keyword, not a number: typed, naming the field
        with pytest.raises(ParameterError, match="dmp_time_step"):
            dmp_step(long, scenario, bad)
