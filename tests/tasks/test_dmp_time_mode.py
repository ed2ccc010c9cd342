"""The task execution's DMP in the thesis's discrete mode, two steps per diff-IK period.

Budget: a few seconds (no contact simulation: the execution's Diagram is simulated on its own).
"""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.errors import ParameterError
from drake_dmp.systems.simulate import simulate_dmp
from drake_dmp.tasks.execution import (
    CONTROL_SUBSTEPS,
    MAX_STEP_RATIO,
    command_dmp,
    coupled_position_dmp,
    dmp_step,
    learn,
    playback_dmp,
)


def _demo(duration: float) -> Demonstration:
    """The thesis's nonlinear position and Euler orientation demos stretched to ``duration``."""
    p = thesis_demo("nonlinear", n_samples=int(20 * duration) + 1, duration=duration)
    o = thesis_demo("euler_nonlinear", n_samples=int(20 * duration) + 1, duration=duration)
    o = Demonstration.from_euler_zyx(o.t, angles=0.3 * o.euler_zyx)  # turns below a half turn
    return Demonstration(p.t, p.positions * 0.1 + [0.7, -0.2, 0.9], o.orientations, p.position_columns)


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


def test_playback_holds_the_diagrams_fixed_step_poses_at_its_steps(scenario):
    """The open-loop DMP as its own rollout: at every step time a controller sees the pose the
    Diagram's discrete state holds then (before that step's update), and after the motion it keeps
    converging to the goal as the Diagram does."""
    model = learn(_demo(10.0), "reach")
    X0 = RigidTransform(RotationMatrix(Rotation.from_rotvec([0.05, -0.1, 0.08]).as_matrix() @ model.orientation.start),
                        model.translation.start + [0.02, -0.03, 0.01])
    goal, R_goal = model.translation.goal + [0.03, 0.02, -0.01], model.orientation.goal
    diagram = command_dmp(model, X0, goal, R_goal, scenario)
    playback = playback_dmp(model, X0, goal, R_goal, scenario, model.duration + 0.5)
    assert playback.get_name() == "dmp" and playback.time_step == diagram.time_step
    assert playback.end_time >= model.duration + 0.5
    simulator = Simulator(diagram)
    context, own = simulator.get_mutable_context(), playback.CreateDefaultContext()
    worst = 0.0
    for k in range(1, round((model.duration + 0.5) / scenario.control.diff_ik_period)):
        simulator.AdvanceTo(k * scenario.control.diff_ik_period)  # the Diagram's update at t is not done yet
        own.SetTime(context.get_time())
        X, Y = (s.GetOutputPort("dmp.pose").Eval(c) for s, c in ((diagram, context), (playback, own)))
        worst = max(worst, np.abs(X.GetAsMatrix34() - Y.GetAsMatrix34()).max())
    assert worst < 1e-10
    own.SetTime(playback.end_time + 5.0)  # held after its end
    np.testing.assert_allclose(playback.GetOutputPort("dmp.pose").Eval(own).translation(),
                               playback.trajectory.positions[-1], atol=0)


def test_no_playback_for_a_continuous_dmp(scenario):
    model = learn(_demo(10.0), "reach")
    X0 = RigidTransform(RotationMatrix(model.orientation.start), model.translation.start)
    assert playback_dmp(model, X0, model.translation.goal, model.orientation.goal, scenario, 4.0, None) is None


def test_coupled_position_dmp_is_the_thesis_diagram_under_a_coupling(scenario):
    """The C++ position DMP with a played-back orientation gives the thesis-step Diagram's poses
    while a coupling acceleration drives it (here a sampled signal of a few m/s^2)."""
    model = learn(_demo(10.0), "reach")
    X0 = RigidTransform(RotationMatrix(Rotation.from_rotvec([0.05, -0.1, 0.08]).as_matrix() @ model.orientation.start),
                        model.translation.start + [0.02, -0.03, 0.01])
    goal, R_goal = model.translation.goal + [0.03, 0.02, -0.01], model.orientation.goal
    end = model.duration + 1.0
    period = scenario.control.diff_ik_period
    runs = {}
    for name, dmp in (("diagram", command_dmp(model, X0, goal, R_goal, scenario)),
                      ("coupled", coupled_position_dmp(model, X0, goal, R_goal, scenario, end))):
        builder = DiagramBuilder()
        builder.AddSystem(dmp)
        times = np.linspace(0.0, end, 40)
        signal = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(
            times, 2.0 * np.sin(np.outer([1.0, 2.0, 3.0], times)))))
        builder.Connect(signal.get_output_port(), dmp.GetInputPort("dmp.coupling_acceleration"))
        velocity = LogVectorOutput(dmp.GetOutputPort("dmp.velocity"), builder, period)
        diagram = builder.Build()
        simulator = Simulator(diagram)
        poses = []
        for k in range(1, round(end / period)):
            simulator.AdvanceTo(k * period)
            poses.append(dmp.GetOutputPort("dmp.pose").Eval(
                diagram.GetSubsystemContext(dmp, simulator.get_context())).GetAsMatrix34())
        runs[name] = np.array(poses), velocity.FindLog(simulator.get_context()).data()
    (X_a, v_a), (X_b, v_b) = runs["diagram"], runs["coupled"]
    assert np.ptp(X_a[:, :, 3], axis=0).min() > 0.01  # it moves
    np.testing.assert_allclose(X_b, X_a, rtol=0, atol=1e-10)
    np.testing.assert_allclose(v_b, v_a, rtol=0, atol=1e-10)
    assert coupled_position_dmp(model, X0, goal, R_goal, scenario, end, None) is None  # continuous: the Diagram
