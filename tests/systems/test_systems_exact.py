"""The exact fixed step (``step="exact"``, C++ linear parts): the numpy rollout to 1e-6, every
variant of its inputs, the orientation kinds it serves and the ones it refuses."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from scipy.spatial.transform import Rotation

from drake_dmp.dmp import so3
from drake_dmp.errors import ParameterError
from drake_dmp.systems.builder import build_dmp_diagram
from drake_dmp.systems.simulate import simulate_dmp

# the inputs each variant builds: goal input (Python forcing) and phase stopping (Python phase)
VARIANTS = {"c++": {}, "goal input": {"goal_port": True}, "phase stopping": {"phase_stop_gain": 50.0},
            "goal input and phase stopping": {"goal_port": True, "phase_stop_gain": 50.0}}


def rotation_angle(a, b) -> float:
    return max(float(np.linalg.norm(so3.rotation_error(x, y))) for x, y in zip(a, b))


def movement(model):
    options = {"samples": 301, "duration": 1.5, "goal": model.translation.goal + [0.2, -0.1, 0.3]}
    if model.orientation is not None:
        options["goal_orientation"] = Rotation.from_rotvec([0.2, -0.3, 0.1]).as_matrix() @ model.orientation.goal
    return options


@pytest.mark.parametrize("variant", ["c++", "phase stopping"])  # goal input: the tests below
@pytest.mark.parametrize("kind", ["log_quaternion", "axes"])
def test_exact_step_matches_the_numpy_rollout(fitted, kind, variant):
    """Nothing connected, every variant is the numpy rollout's exact scheme (the same second-order
    hold of the forcing): within 1e-6 m / rad of it and of its solve_ivp reference."""
    model = fitted(kind)
    options = movement(model)
    traj = simulate_dmp(model, integrator="exact", **options, **VARIANTS[variant])
    for ref in (model.rollout(**options), model.rollout(method="rk", **options)):
        assert np.abs(traj.positions - ref.positions).max() < 1e-6
        assert rotation_angle(traj.orientations, ref.orientations) < 1e-6
    ref = model.rollout(**options)
    assert np.abs(traj.velocities - ref.velocities).max() < 1e-6
    assert np.abs(traj.accelerations - ref.accelerations).max() < 1e-6
    assert np.abs(traj.angular_velocities - ref.angular_velocities).max() < 1e-6
    alpha_x = model.translation.gains.alpha_x
    assert np.allclose(traj.phase, np.exp(-alpha_x * traj.t / (options["duration"] / model.phase_horizon)), rtol=1e-12)


def test_exact_step_of_a_translation_only_model(pose_demo):
    import drake_dmp
    from drake_dmp.demonstrations.types import Demonstration

    model = drake_dmp.fit(Demonstration(pose_demo.t, pose_demo.positions), n_basis=100)
    options = movement(model)
    for variant in VARIANTS.values():
        traj = simulate_dmp(model, integrator="exact", **options, **variant)
        assert np.abs(traj.positions - model.rollout(method="rk", **options).positions).max() < 1e-6


def test_exact_step_goal_input_moves_the_goal(fitted):
    """A goal fed to dmp.goal while running equals a rollout to that goal (fed from the start) and
    holds it at the end."""
    model = fitted("axes")
    options = movement(model)
    goal, rotation = options["goal"], options["goal_orientation"]
    dt = options["duration"] / (options["samples"] - 1)
    diagram = build_dmp_diagram(model, duration=options["duration"], time_step=dt, step="exact", goal_port=True)
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.GetInputPort("dmp.goal").FixValue(context, goal)
    diagram.GetInputPort("dmp.goal_orientation").FixValue(context, Rotation.from_matrix(rotation).as_quat()[[3, 0, 1, 2]])
    simulator.AdvanceTo(options["duration"])
    ref = model.rollout(**options)
    assert np.abs(diagram.GetOutputPort("dmp.position").Eval(context) - ref.positions[-1]).max() < 1e-6
    simulator.AdvanceTo(4 * options["duration"])
    assert np.abs(diagram.GetOutputPort("dmp.position").Eval(context) - goal).max() < 1e-4


def test_exact_step_phase_stopping_holds_the_phase(fitted):
    """With a tracking error on dmp.coupling the phase follows the closed form with
    tau' = tau (1 + alpha_e |e|^2), with or without the goal input."""
    model = fitted("axes")
    duration, dt = 1.5, 1.5 / 300
    out = []
    for goal_port in (False, True):
        diagram = build_dmp_diagram(model, duration=duration, time_step=dt, step="exact", phase_stop_gain=100.0,
                                    goal_port=goal_port)
        simulator = Simulator(diagram)
        context = simulator.get_mutable_context()
        diagram.GetInputPort("dmp.coupling").FixValue(context, [0.1, 0.0, 0.0])
        if goal_port:
            diagram.GetInputPort("dmp.goal").FixValue(context, model.translation.goal)
            diagram.GetInputPort("dmp.goal_orientation").FixValue(
                context, Rotation.from_matrix(model.orientation.goal).as_quat()[[3, 0, 1, 2]])
        simulator.AdvanceTo(0.5 * duration)
        context = simulator.get_context()
        out.append((diagram.GetOutputPort("dmp.phase").Eval(context)[0],
                    diagram.GetOutputPort("dmp.position").Eval(context)))
    assert out[0][0] == pytest.approx(np.exp(-0.25 * model.phase_horizon), rel=1e-9)
    assert np.abs(out[0][1] - out[1][1]).max() < 1e-9


def test_exact_step_refuses_what_it_cannot_step(fitted):
    for kind in ("matrix", "quaternion"):  # nonlinear on SO(3)
        with pytest.raises(ParameterError, match="step"):
            build_dmp_diagram(fitted(kind), time_step=0.01, step="exact")
    with pytest.raises(ParameterError, match="step"):
        build_dmp_diagram(fitted("axes"), time_step=0.01, step="rk4")


def test_exact_step_ports(fitted):
    """The C++ variant exports only the coupling acceleration (its matrices hold the built tau);
    phase stopping adds dmp.coupling, the goal input dmp.goal and dmp.goal_orientation; the outputs stay."""
    model = fitted("axes")

    def names(**options):
        d = build_dmp_diagram(model, time_step=0.01, step="exact", **options)
        return ({d.get_input_port(i).get_name() for i in range(d.num_input_ports())},
                {d.get_output_port(i).get_name() for i in range(d.num_output_ports())})

    inputs, outputs = names()
    assert inputs == {"dmp.coupling_acceleration"}
    assert {"dmp.pose", "dmp.spatial_velocity", "dmp.position", "dmp.velocity", "dmp.acceleration",
            "dmp.phase", "dmp.rotation_matrix", "dmp.angular_velocity"} <= outputs
    assert names(phase_stop_gain=1.0)[0] == {"dmp.coupling", "dmp.coupling_acceleration"}
    assert names(goal_port=True, phase_stop_gain=1.0)[0] == {"dmp.coupling", "dmp.coupling_acceleration", "dmp.goal",
                                                            "dmp.goal_orientation"}
