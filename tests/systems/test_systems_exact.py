"""The exact fixed step (``step="exact"``, C++ linear parts): the numpy rollout to 1e-6, every
variant of its inputs, the orientation kinds it serves and the ones it refuses."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, Sine
from scipy.spatial.transform import Rotation

import drake_dmp
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import so3
from drake_dmp.dmp.dynamics import forcing
from drake_dmp.errors import ParameterError
from drake_dmp.systems import exact
from drake_dmp.systems.builder import build_dmp_diagram
from drake_dmp.systems.canonical import CanonicalSystem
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


@pytest.mark.parametrize("scaling", ["per_axis", "goal_shift"])  # goal_shift: the goal scaling reads the phases
def test_exact_step_of_a_translation_only_model(pose_demo, scaling):
    model = drake_dmp.fit(Demonstration(pose_demo.t, pose_demo.positions), n_basis=100, scaling=scaling)
    options = movement(model)
    for variant in VARIANTS.values():
        traj = simulate_dmp(model, integrator="exact", **options, **variant)
        assert np.abs(traj.positions - model.rollout(method="rk", **options).positions).max() < 1e-6


@pytest.mark.parametrize("scaling", ["per_axis", "goal_shift", "rotodilation"])
def test_exact_step_builds_the_step_phases_only_for_a_scaling_that_reads_them(pose_demo, scaling):
    """With a goal input the canonical system has the phases across the step only where the goal's
    scaling reads them (goal_shift's offset, rotodilation's Python forcing); the ports are the same."""
    model = drake_dmp.fit(Demonstration(pose_demo.t, pose_demo.positions), n_basis=30, scaling=scaling)
    reads = scaling != "per_axis"
    for stopping in (0.0, 1.0):
        diagram = build_dmp_diagram(model, goal_port=True, time_step=0.01, step="exact", phase_stop_gain=stopping)
        canonical = diagram.systems["canonical"]
        assert ("canonical.phases" in diagram.systems) == (reads or stopping != 0.0)
        assert canonical.get_output_port().size() == (1 if stopping == 0.0 else 5) + (2 if stopping else 3) * reads
        names = {diagram.get_input_port(i).get_name() for i in range(diagram.num_input_ports())}
        assert {"dmp.goal", "dmp.coupling_acceleration"} <= names
        assert ("dmp.coupling" in names) == (stopping != 0.0)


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


def test_affine_scaling_is_the_models_scaling(pose_demo):
    """The goal's scaling probed once (per_axis, goal_shift) is the model's at any goal; the
    rotodilation, not affine in the goal, is refused (it keeps the Python forcing)."""

    demo = Demonstration(pose_demo.t, pose_demo.positions)
    rng = np.random.default_rng(3)
    for scaling in ("per_axis", "goal_shift", "rotodilation"):
        dmp = drake_dmp.fit(demo, n_basis=20, scaling=scaling).translation

        def terms_of(goal, dmp=dmp):
            return dmp.scaling_terms(dmp.start, goal)

        terms = exact.affine_scaling(terms_of, dmp.goal)
        if scaling == "rotodilation":
            assert terms is None
            continue
        for goal in rng.normal(size=(4, 3)):
            s, b = terms_of(goal)
            assert np.allclose(terms[0][0] + np.tensordot(goal, terms[0][1:], 1), s, atol=1e-12)
            assert np.allclose(terms[1][0] + goal @ terms[1][1:], b, atol=1e-12)


@pytest.mark.parametrize("scaling", ["per_axis", "goal_shift"])
def test_cpp_goal_forcing_is_the_forcing_formula(pose_demo, scaling):
    """The C++ product of the goal input's matrix equals dynamics.forcing at the step's phases (the
    phases are an input only where the scaling has an offset: goal_shift)."""

    dmp = drake_dmp.fit(Demonstration(pose_demo.t, pose_demo.positions), n_basis=30, scaling=scaling).translation

    def terms_of(goal):
        return dmp.scaling_terms(dmp.start, goal)

    terms = exact.affine_scaling(terms_of, dmp.goal)
    assert exact.offsets(terms) == (scaling == "goal_shift")
    matrix, product = exact.goal_forcing(terms, 3, coupling=True)
    x = np.array([0.7, 0.65, 0.6])
    goal, coupling = dmp.goal + [0.1, -0.2, 0.05], np.array([1.0, 2.0, 3.0])
    unscaled = forcing(x, dmp.weights, dmp.basis.centers, dmp.basis.widths, np.eye(3), np.zeros(3))
    phases = x if exact.offsets(terms) else []
    m_context, context = matrix.CreateDefaultContext(), product.CreateDefaultContext()
    matrix.get_input_port().FixValue(m_context, goal)
    product.get_input_port_A().FixValue(context, matrix.get_output_port().Eval(m_context))
    state = np.arange(6.0)  # (y, v) of the transformation system, passed through
    product.get_input_port_w_in().FixValue(context, np.concatenate([state, unscaled.reshape(-1), phases, goal,
                                                                    coupling]))
    out = product.get_output_port_w_out().Eval(context)
    ref = forcing(x, dmp.weights, dmp.basis.centers, dmp.basis.widths, *terms_of(goal))
    assert np.allclose(out[6:15], ref.reshape(-1), rtol=1e-12, atol=1e-9)
    assert np.array_equal(out[:6], state) and np.array_equal(out[15:], np.concatenate([goal, coupling]))


def test_cpp_stopped_phase_is_the_canonical_systems(fitted):
    """The C++ stopped phase steps as the Python CanonicalSystem's closed form (one formula), and
    its table inputs are the knot coordinate of the step's middle and end, modulo the periods."""
    tau, alpha_x, alpha_e, dt, e = 0.3, 1.0, 50.0, 0.01, np.array([0.1, -0.05, 0.02])
    rates, canonical = exact.canonical_stopping(tau, alpha_x, alpha_e, 3, dt, 1.0, phases=True)
    python = CanonicalSystem(alpha_x, tau, alpha_e=alpha_e, coupling_size=3, time_step=dt)
    context = python.CreateDefaultContext()
    python.coupling_port.FixValue(context, e)
    context.SetDiscreteState(0, [0.4])
    r_context = rates.CreateDefaultContext()
    rates.get_input_port().FixValue(r_context, e)
    advances = rates.get_output_port().Eval(r_context)
    c_context = canonical.CreateDefaultContext()
    canonical.get_input_port().FixValue(c_context, advances)
    u = -np.log(0.4) * tau / alpha_x / (dt / exact.KNOTS_PER_STEP)
    c_context.SetDiscreteState(0, [u])
    out = canonical.get_output_port().Eval(c_context)
    assert np.allclose(out[[0, 5, 6]], python.phase_step_port.Eval(context), rtol=1e-13)
    _, c1, c2 = exact.table_shape(1.0, dt)
    for i, advance in enumerate(advances):
        assert np.allclose(out[1 + 2 * i:3 + 2 * i], np.mod(u + advance, [c1, c2]), rtol=1e-12)
    assert canonical.CreateDefaultContext().get_discrete_state_vector().GetAtIndex(0) == 0.0  # u = 0: x = 1


def test_exact_step_stopped_phase_table_error(pose_demo):
    """While the phase is stopped it leaves the tables' knots: the forcing tables' interpolation
    stays within 1e-6 m of the forcing evaluated at every step (the Python forcing term of a
    rotodilation goal input, same C++ phase) under a strong, varying tracking error."""


    model = drake_dmp.fit(Demonstration(pose_demo.t, pose_demo.positions), n_basis=200, scaling="rotodilation")
    dt = 1.0 / 300
    logs = []
    for goal_port in (False, True):
        diagram = build_dmp_diagram(model, duration=1.0, time_step=dt, step="exact", phase_stop_gain=50.0,
                                    goal_port=goal_port)
        names = {diagram.systems[n].__class__.__name__ for n in diagram.systems}
        assert ("ForcingTerm" in names) == goal_port
        builder = DiagramBuilder()
        builder.AddSystem(diagram)
        error = builder.AddSystem(Sine(np.array([0.1, 0.05, 0.0]), np.array([3.0, 5.0, 1.0]), np.zeros(3), True))
        builder.Connect(error.get_output_port(0), diagram.GetInputPort("dmp.coupling"))
        sink = LogVectorOutput(diagram.GetOutputPort("dmp.position"), builder, dt)
        simulator = Simulator(builder.Build())
        simulator.get_mutable_context()
        if goal_port:
            diagram.GetInputPort("dmp.goal").FixValue(diagram.GetMyMutableContextFromRoot(simulator.get_mutable_context()),
                                                      model.translation.goal)
        simulator.AdvanceTo(1.0)
        logs.append(sink.FindLog(simulator.get_context()).data())
    assert 1e-9 < np.abs(logs[0] - logs[1]).max() < 1e-6
