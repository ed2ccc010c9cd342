"""The DMP Diagram simulated by Drake against an independent ODE solution, the numpy rollout and
the thesis's fixed-step update."""

import logging

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from drake_dmp.dmp import dynamics, rotations, so3
from drake_dmp.dmp.phase import tau_for
from drake_dmp.errors import ParameterError
from drake_dmp.systems.builder import build_dmp_diagram
from drake_dmp.systems.simulate import simulate_dmp

log = logging.getLogger(__name__)


def reference_solution(model, t, start, goal, r0, rg):
    """(y, R) by scipy's DOP853 at rtol 1e-11 on the state (x, y, v, R, omega), written here from
    the formulas: 2.3 canonical, 2.4 forcing, 2.3 transformation, 2.14 rotation with dR/dt = [w]x R."""
    tau = tau_for(t[-1], model.phase_horizon)
    p, o = model.translation, model.orientation
    s_p, b_p = p.scaling_terms(start, goal)
    s_o, b_o = o.scaling_terms(r0, rg)
    k, d, ax = p.gains.alpha_y, p.gains.alpha_y_dot, p.gains.alpha_x

    def psi_mix(x, basis, weights):
        psi = np.exp(-basis.widths * (x - basis.centers) ** 2)
        return psi @ weights / psi.sum()

    def rhs(_, s):
        x, y, v, r, w = s[0], s[1:4], s[4:7], s[7:16].reshape(3, 3), s[16:]
        f_p = x * (s_p @ psi_mix(x, p.basis, p.weights) + b_p)
        f_o = x * (s_o @ psi_mix(x, o.basis, o.weights) + b_o)
        a = (d * (k * (goal - y) - tau * v) + f_p) / tau**2
        e = rg @ r.T
        angle = np.arccos(np.clip((np.trace(e) - 1) / 2, -1, 1))
        gamma = angle / (2 * np.sin(angle)) * np.array([e[2, 1] - e[1, 2], e[0, 2] - e[2, 0], e[1, 0] - e[0, 1]])
        alpha = (d * (k * gamma - tau * w) + f_o) / tau**2
        w_hat = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        return np.concatenate([[-ax * x / tau], v, a, (w_hat @ r).ravel(), alpha])

    s0 = np.concatenate([[1.0], start, np.zeros(3), r0.ravel(), np.zeros(3)])
    sol = solve_ivp(rhs, (0, t[-1]), s0, method="DOP853", t_eval=t, rtol=1e-11, atol=1e-12)
    return sol.y[1:4].T, sol.y[7:16].T.reshape(-1, 3, 3)


@pytest.mark.parametrize("seed", [0, 1])
def test_diagram_agrees_with_independent_ode_solution(random_model, seed):
    model = random_model(seed, duration=1.2)
    rng = np.random.default_rng(100 + seed)
    start, goal = rng.normal(size=3), rng.normal(size=3)
    r0 = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    rg = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    stats = {}
    traj = simulate_dmp(model, samples=61, start=start, goal=goal, start_orientation=r0,
                        goal_orientation=rg, stats=stats)
    y_ref, r_ref = reference_solution(model, traj.t, start, goal, r0, rg)
    log.info("RK3 (default accuracy): %s", stats)
    errors = (float(np.abs(traj.positions - y_ref).max()), float(np.abs(traj.orientations - r_ref).max()))
    assert max(errors) < 1e-6, errors
    assert rotations.orthonormality_error(traj.orientations) < 1e-9
    assert np.allclose(traj.t, np.linspace(0, 1.2, 61), atol=1e-12)


def max_errors(traj, ref) -> dict:
    """Largest absolute differences per output (floats, so a failure prints a short message)."""
    pairs = {"positions": (traj.positions, ref.positions), "velocities": (traj.velocities, ref.velocities),
             "orientations": (traj.orientations, ref.orientations),
             "angular_velocities": (traj.angular_velocities, ref.angular_velocities)}
    return {k: float(np.abs(a - b).max()) for k, (a, b) in pairs.items()}


@pytest.mark.parametrize("kind", ["matrix", "quaternion", "axes"])
def test_diagram_agrees_with_numpy_rollout(fitted, kind):
    """Against the numpy solve_ivp reference (``method="rk"``) tightly, and its fast default loosely
    (a fixed-step RK4 / first-order-hold scheme of its own: positions to ~1e-6, velocities ~1e-4
    at this sample spacing)."""
    model = fitted(kind)
    options = {"samples": 81, "duration": 1.5, "goal": model.translation.goal + [0.2, -0.1, 0.3],
                   "goal_orientation": Rotation.from_rotvec([0.2, -0.3, 0.1]).as_matrix() @ model.orientation.goal}
    stats = {}
    traj = simulate_dmp(model, stats=stats, **options)
    log.info("%s: %d derivative evaluations, %d steps, %.2f s", kind, stats["derivative_evaluations"],
             stats["steps"], stats["wall_time"])
    tight = max_errors(traj, model.rollout(method="rk", **options))
    assert max(tight["positions"], tight["orientations"]) < 1e-6, tight
    assert max(tight["velocities"], tight["angular_velocities"]) < 1e-5, tight
    loose = max_errors(traj, model.rollout(**options))
    assert max(loose["positions"], loose["orientations"]) < 1e-5, loose
    assert rotations.orthonormality_error(traj.orientations) < 1e-9
    assert stats["derivative_evaluations"] < 20000


@pytest.mark.parametrize("kind,preset", [("matrix", "thesis"), ("quaternion", "default"), ("axes", "thesis")])
def test_thesis_fixed_step_equals_thesis_update(fitted, kind, preset):
    model = fitted(kind, preset)
    options = {"start": model.translation.start - 0.1, "goal": model.translation.goal + 0.2,
                   "start_orientation": Rotation.from_rotvec([0.0, 0.1, 0.2]).as_matrix() @ model.orientation.start,
                   "goal_orientation": Rotation.from_rotvec([0.3, 0.0, -0.2]).as_matrix() @ model.orientation.goal}
    stats = {}
    traj = simulate_dmp(model, samples=120, integrator="thesis", stats=stats, **options)
    ref = model.rollout(samples=120, method="thesis", **options)
    assert stats["discrete_updates"] == 119 and stats["derivative_evaluations"] == 0
    errors = max_errors(traj, ref)
    assert max(errors["positions"], errors["orientations"]) < 1e-12, errors
    assert max(errors["velocities"], errors["angular_velocities"]) < 1e-11, errors
    assert rotations.orthonormality_error(traj.orientations) < 1e-9


def test_thesis_update_written_out_by_hand(random_model):
    """The discrete mode is 2.13/2.21/2.23 itself: replay it step by step here."""
    model = random_model(3, duration=2.0)  # dt alpha_y_dot / tau = 1.25: explicit steps stay stable
    p, o = model.translation, model.orientation
    n = 101
    traj = simulate_dmp(model, samples=n, integrator="thesis")
    dt, tau = 2.0 / (n - 1), tau_for(2.0, model.phase_horizon)
    s_p, b_p = p.scaling_terms(p.start, p.goal)
    s_o, b_o = o.scaling_terms(o.start, o.goal)
    y, v, r, w = p.start.copy(), np.zeros(3), o.start.copy(), np.zeros(3)
    for i in range(1, n):
        x = np.exp(-p.gains.alpha_x * (i - 1) * dt / tau)
        f_p = dynamics.forcing(x, p.weights, p.basis.centers, p.basis.widths, s_p, b_p)
        f_o = dynamics.forcing(x, o.weights, o.basis.centers, o.basis.widths, s_o, b_o)
        v = v + dt * dynamics.transformation_acceleration(p.goal - y, v, f_p, tau, 25.0, 4.0)
        y = y + dt * v
        w = w + dt * dynamics.transformation_acceleration(so3.rotation_error(o.goal, r), w, f_o, tau, 25.0, 4.0)
        r = Rotation.from_rotvec(dt * w).as_matrix() @ r
        errors = (float(np.abs(traj.positions[i] - y).max()), float(np.abs(traj.orientations[i] - r).max()))
        assert max(errors) < 1e-12, (i, errors)


def test_temporal_scale_input_slows_the_movement(fitted):
    """Fixing dmp.temporal_scale to tau' = 2 tau is the rollout with twice the duration."""
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig

    model = fitted("matrix")
    diagram = build_dmp_diagram(model)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(SimulatorConfig(accuracy=1e-7), simulator)
    context = simulator.get_mutable_context()
    diagram.GetInputPort("dmp.temporal_scale").FixValue(context, [2.0 * diagram.tau])
    simulator.AdvanceTo(2.0 * model.duration)
    ref = model.rollout(duration=2.0 * model.duration, samples=11, method="rk")
    y = diagram.GetOutputPort("dmp.position").Eval(context)
    quat = diagram.GetOutputPort("dmp.quaternion").Eval(context)
    errors = (float(np.abs(y - ref.positions[-1]).max()),
              float(np.abs(rotations.quat_to_matrix(quat) - ref.orientations[-1]).max()))
    assert max(errors) < 1e-5, errors


def test_simulate_rejects_bad_arguments(fitted):
    model = fitted("matrix")
    with pytest.raises(ParameterError, match="samples"):
        simulate_dmp(model, samples=1)
    with pytest.raises(ParameterError, match="duration"):
        simulate_dmp(model, duration=-1.0)
    with pytest.raises(ParameterError, match="integrator"):
        simulate_dmp(build_dmp_diagram(model), integrator="thesis")


def test_thesis_mode_with_too_few_samples_names_samples_and_duration(fitted):
    """The caller passed samples, not a time step: the divergence guard names what it chose."""
    model = fitted("matrix")
    with pytest.raises(ParameterError, match=r"^samples=6: .*duration="):
        simulate_dmp(model, samples=6, integrator="thesis")
    with pytest.raises(ParameterError, match=r"^samples=6: "):  # the numpy rollout says the same
        model.rollout(samples=6, method="thesis")


def test_a_callers_diagram_can_be_simulated_twice_and_still_wired(fitted):
    """simulate_dmp samples a given DmpDiagram by stepping, leaving it free to get a parent."""
    from pydrake.systems.framework import DiagramBuilder

    model = fitted("quaternion", "thesis")
    diagram = build_dmp_diagram(model, time_step=model.duration / 99)
    first = simulate_dmp(diagram, samples=100, integrator="thesis")
    second = simulate_dmp(diagram, samples=100, integrator="thesis")
    ref = model.rollout(samples=100, method="thesis")
    assert max(max_errors(first, ref).values()) < 1e-11
    assert max(max_errors(second, ref).values()) < 1e-11
    builder = DiagramBuilder()
    builder.AddSystem(diagram)
    builder.ExportOutput(diagram.GetOutputPort("dmp.pose"), "pose")
    assert builder.Build().num_output_ports() == 1
