"""The log-quaternion orientation DMP (Koutras & Doulgeri 2020) against Ude's quaternion DMP.

Ude's DMP integrates ``omega`` with the spring on ``gamma = 2 log(q_g * conj(q))``; beyond
``|gamma| = pi`` that system amplifies errors.  The ``"log_quaternion"`` kind is linear in
``gamma`` and stays accurate there: the 10-s Euler-nonlinear demo (313 deg from its goal at most)
is the case that tells them apart.  Budget: about 10 s.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydrake.common.eigen_geometry import Quaternion
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.thesis import thesis_cases, thesis_demo, thesis_function
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import rotations, so3
from drake_dmp.dmp.learn import fit
from drake_dmp.dmp.model import load
from drake_dmp.dmp.rollout import RolloutOptions
from drake_dmp.errors import ParameterError

AXIS = np.array([0.0, 0.6, 0.8])
vec = st.tuples(*[st.floats(-1.0, 1.0)] * 3).map(np.array)


def turn_demo(degrees: float, samples: int = 200) -> Demonstration:
    """A minimum-jerk turn of ``degrees`` about ``AXIS`` over 2 s (as in test_half_turns)."""
    t = np.linspace(0.0, 2.0, samples)
    s = t / 2.0
    angle = np.radians(degrees) * (10 * s**3 - 15 * s**4 + 6 * s**5)
    return Demonstration(t, None, Rotation.from_rotvec(angle[:, None] * AXIS).as_matrix() @ Rotation.from_euler("ZYX", [0.3, -0.2, 0.5]).as_matrix())


def angle_deg(a, b) -> np.ndarray:
    return np.degrees(np.linalg.norm(so3.rotation_error(a, b), axis=-1))


def euler_demo(duration: float) -> Demonstration:
    t = np.linspace(0.0, duration, 500)
    return Demonstration.from_euler_zyx(t, angles=thesis_function("euler_nonlinear", t), name="euler_nonlinear")


def rms_rad(traj, demo) -> float:
    return float(np.sqrt(np.mean(np.radians(angle_deg(traj.orientations, demo.orientations)) ** 2)))


@settings(max_examples=60, deadline=None)
@given(direction=vec, omega=vec, angle=st.floats(0.0, 2 * np.pi - 0.3))
def test_log_error_rate_is_the_derivative_of_the_quaternion_error(direction, omega, angle):
    """``gamma' = -J_r^-1 omega`` on either side of pi, and ``omega_from_log_error_rate`` inverts it."""
    n = np.linalg.norm(direction)
    gamma = angle * direction / n if n > 1e-3 else np.zeros(3)
    q_goal = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_quat(scalar_first=True)
    e = Quaternion(Rotation.from_rotvec(gamma).as_quat(scalar_first=True))  # exp(gamma / 2), sign kept
    q = e.inverse().multiply(Quaternion(q_goal)).wxyz()  # so quat_error(q_goal, q) = gamma
    np.testing.assert_allclose(so3.quat_error(q_goal, q), gamma, atol=1e-9)
    h = 1e-6
    fd = (so3.quat_error(q_goal, so3.advance_quaternion(q, h * omega))
          - so3.quat_error(q_goal, so3.advance_quaternion(q, -h * omega))) / (2 * h)
    rate = so3.log_error_rate(gamma, omega)
    np.testing.assert_allclose(rate, fd, atol=2e-5 * (1 + np.abs(fd).max()))
    np.testing.assert_allclose(so3.omega_from_log_error_rate(gamma, rate), omega, atol=1e-9 * (1 + np.abs(rate).max()))


def test_log_quaternion_kind_is_accurate_where_the_error_exceeds_pi():
    demo = euler_demo(10.0)
    quat = rms_rad(fit(demo, rotation_basis=100, orientation="quaternion").rollout(), demo)
    model = fit(demo, rotation_basis=100, orientation="log_quaternion")
    log_q = rms_rad(model.rollout(), demo)
    print(f"\n10-s Euler-nonlinear, rot RMS: quaternion {quat:.2e} rad, log_quaternion {log_q:.2e} rad")
    assert log_q < 3e-3 and log_q < quat / 20  # measured 1.2e-3 vs 5.2e-2 (CartesianDMP: 1.1e-2)
    ref = model.rollout(method="rk")
    assert angle_deg(ref.orientations, model.rollout().orientations).max() < 5e-4  # deg; measured 1.0e-4


def test_log_quaternion_kind_is_as_good_as_ude_on_the_one_second_demo():
    demo = euler_demo(1.0)
    quat = rms_rad(fit(demo, rotation_basis=100, orientation="quaternion").rollout(), demo)
    log_q = rms_rad(fit(demo, rotation_basis=100, orientation="log_quaternion").rollout(), demo)
    assert log_q <= 1.02 * quat  # measured 5.40e-5 vs 5.41e-5


@pytest.mark.parametrize("preset", ["default", "thesis"])
def test_log_quaternion_kind_is_as_good_on_the_thesis_rotation_cases(preset):
    for name, case in thesis_cases().items():
        if case.kind != "rotation":
            continue
        demo = thesis_demo(name)
        worst = {kind: angle_deg(fit(demo, rotation_basis=case.n_basis, orientation=kind, preset=preset)
                                 .rollout().orientations, demo.orientations).max()
                 for kind in ("quaternion", "log_quaternion")}
        assert worst["log_quaternion"] <= 1.01 * worst["quaternion"] + 1e-6, (name, worst)  # e.g. 0.81 vs 0.82 deg


@pytest.mark.parametrize("degrees", [181.0, 200.0, 300.0])
def test_log_quaternion_kind_reproduces_turns_beyond_a_half_turn(degrees, tmp_path):
    demo = turn_demo(degrees)
    model = fit(demo, orientation="log_quaternion")
    assert np.degrees(np.linalg.norm(model.orientation.displacement())) == pytest.approx(degrees, abs=1e-6)
    back = load(model.save(tmp_path / "m.json"))
    assert back.orientation.kind == "log_quaternion"
    np.testing.assert_allclose(back.rollout().orientations, model.rollout().orientations, atol=1e-12)
    for method in ("exact", "thesis", "rk"):
        err = angle_deg(model.rollout(method=method).orientations, demo.orientations)
        assert err.max() < 5.0 and err[-1] < 0.1, (method, err.max(), err[-1])


def test_log_quaternion_kind_reaches_new_goals_the_demonstrated_way_round():
    model = fit(turn_demo(300.0), orientation="log_quaternion")
    r0 = model.orientation.start
    for degrees in (280.0, 320.0):
        goal = Rotation.from_rotvec(np.radians(degrees) * AXIS).as_matrix() @ r0
        traj = model.rollout(goal_orientation=goal, options=RolloutOptions(start_angular_velocity=[0.01, 0.0, -0.02]))
        assert angle_deg(goal, traj.orientations[-1]) < 0.1
        q = traj.quaternions
        travelled = np.linalg.norm(so3.quat_error(q[-1], q[0]))
        assert np.degrees(travelled) == pytest.approx(degrees, abs=0.5)
    # the start angular velocity is the one given, and the output's omega is that of R(t)
    traj = model.rollout(options=RolloutOptions(start_angular_velocity=[0.1, -0.2, 0.3]), samples=2001)
    np.testing.assert_allclose(traj.angular_velocities[0], [0.1, -0.2, 0.3], atol=1e-12)
    dt = traj.t[1] - traj.t[0]
    mid = so3.rotation_error(traj.orientations[2:], traj.orientations[:-2]) / (2 * dt)
    np.testing.assert_allclose(mid, traj.angular_velocities[1:-1], atol=2e-3 * np.abs(mid).max())


def test_the_drake_diagram_rolls_the_log_quaternion_kind_out_like_the_numpy_rollout():
    from drake_dmp.systems.builder import build_dmp_diagram
    from drake_dmp.systems.simulate import simulate_dmp

    t = np.linspace(0.0, 2.0, 100)
    demo = Demonstration.from_euler_zyx(t, positions=np.stack([t, t**2, np.sin(t)], -1),
                                        angles=thesis_function("euler_nonlinear", 3 * t))  # 227 deg from its goal at most
    model = fit(demo, n_basis=30, rotation_basis=30, orientation="log_quaternion")
    options = {"start_orientation": Rotation.from_rotvec([0.0, 0.1, 0.2]).as_matrix() @ model.orientation.start,
               "goal_orientation": Rotation.from_rotvec([0.3, 0.0, -0.2]).as_matrix() @ model.orientation.goal}
    w0 = [0.2, -0.1, 0.0]
    for integrator, method, tol in (("runge_kutta3", None, 2e-3), ("thesis", "thesis", 1e-9)):
        traj = simulate_dmp(model, samples=100, integrator=integrator, start_angular_velocity=w0, **options)
        ref = model.rollout(samples=100, method=method, options=RolloutOptions(start_angular_velocity=w0), **options)
        assert angle_deg(ref.orientations, traj.orientations).max() < tol, integrator
        np.testing.assert_allclose(traj.angular_velocities, ref.angular_velocities, atol=50 * tol)
    with pytest.raises(ParameterError, match="goal_port"):
        build_dmp_diagram(model, goal_port=True)


def test_the_log_view_has_the_orientation_dmps_scaling():
    model = fit(turn_demo(250.0, samples=60), orientation="log_quaternion", rotation_basis=20)
    o = model.orientation
    goal = Rotation.from_rotvec([0.2, -0.3, 0.1]).as_matrix() @ o.goal
    for scaling in ("per_axis", "goal_shift", "rotodilation"):
        o.scaling = scaling
        s, b = o.log_view().scaling_terms(-o.displacement(o.start, goal), np.zeros(3))
        s_ref, b_ref = o.scaling_terms(o.start, goal)
        np.testing.assert_allclose(s, s_ref, atol=1e-12)
        np.testing.assert_allclose(b, b_ref, atol=1e-12)


LONG_TURN = fit(turn_demo(200.0, samples=100), orientation="log_quaternion", rotation_basis=30)


@settings(max_examples=15, deadline=None)
@given(goal=vec, start=vec, omega=vec)
def test_log_quaternion_rollout_reaches_any_goal_and_agrees_with_solve_ivp(goal, start, omega):
    """New starts and goals (up to ~100 deg away from the demonstrated ones) and start rates."""
    o = LONG_TURN.orientation
    r0 = Rotation.from_rotvec(1.0 * start).as_matrix() @ o.start
    rg = Rotation.from_rotvec(0.8 * goal).as_matrix() @ o.goal
    kwargs = {"start_orientation": r0, "goal_orientation": rg, "options": RolloutOptions(start_angular_velocity=omega), "samples": 150}
    exact = LONG_TURN.rollout(**kwargs)
    ref = LONG_TURN.rollout(method="rk", **kwargs)
    assert angle_deg(ref.orientations, exact.orientations).max() < 1e-3
    assert angle_deg(rg, exact.orientations[-1]) < 0.5  # the phase has decayed to e^-5: near the goal
    assert angle_deg(r0, exact.orientations[0]) < 1e-9
    np.testing.assert_allclose(exact.angular_velocities[0], omega, atol=1e-9)


def q_space_reference(model, t, r0, rg, w0):
    """``(R, omega)`` of the log_quaternion DMP by DOP853 on ``(q, y')``, written here in terms of ``q``.

    ``y = -quat_error(q_g, q)`` and ``y'' = (alpha_y_dot (alpha_y (0 - y) - tau y') + F) / tau^2``;
    ``q`` moves with ``omega = -J^-1 y'``, ``J = d quat_error / d delta`` at ``q = exp(delta / 2) * q``
    taken by central differences: no J_r formula, no log_error_rate, no translation_rollout.
    """
    from scipy.integrate import solve_ivp

    from drake_dmp.dmp import dynamics
    from drake_dmp.dmp.phase import phase, tau_for

    o = model.orientation
    g = o.gains
    tau = tau_for(t[-1], model.phase_horizon)
    s, b = o.scaling_terms(r0, rg)
    q0, qg = o.quaternions(r0, rg)

    def jac(q):
        cols = []
        for k in range(3):
            d = np.zeros(3)
            d[k] = 1e-6
            plus = so3.advance_quaternion(q, d)
            minus = so3.advance_quaternion(q, -d)
            cols.append((so3.quat_error(qg, plus) - so3.quat_error(qg, minus)) / 2e-6)
        return np.stack(cols, -1)

    def rhs(time, state):
        q, ydot = state[:4] / np.linalg.norm(state[:4]), state[4:]
        y = -so3.quat_error(qg, q)
        w = np.linalg.solve(jac(q), -ydot)
        qdot = so3.quat_rate(q, w)
        f = dynamics.forcing(phase(time, tau, g.alpha_x), o.weights, o.basis.centers, o.basis.widths, s, b)
        return np.concatenate([qdot, (g.alpha_y_dot * (g.alpha_y * -y - tau * ydot) + f) / tau**2])

    state0 = np.concatenate([q0, -jac(q0) @ np.asarray(w0, float)])
    sol = solve_ivp(rhs, (t[0], t[-1]), state0, method="DOP853", t_eval=t, rtol=1e-10, atol=1e-11)
    q = sol.y[:4].T / np.linalg.norm(sol.y[:4].T, axis=-1, keepdims=True)
    omega = np.array([np.linalg.solve(jac(qi), -yd) for qi, yd in zip(q, sol.y[4:].T)])
    return rotations.quat_to_matrix(q), omega


@pytest.mark.parametrize("turn,w0", [((0.3, -0.2, 0.4), (0.1, -0.2, 0.3)), ((-0.5, 0.1, 0.0), (0.0, 0.0, 0.0))])
def test_log_quaternion_rollout_agrees_with_an_independent_q_space_reference(turn, w0):
    """Not two integrations of one linear system: the reference integrates q itself."""
    o = LONG_TURN.orientation
    r0, rg = Rotation.from_rotvec(np.array(turn)).as_matrix() @ o.start, Rotation.from_rotvec(0.5 * np.array(turn)).as_matrix() @ o.goal
    t = np.linspace(0.0, LONG_TURN.duration, 120)
    traj = LONG_TURN.rollout(start_orientation=r0, goal_orientation=rg, options=RolloutOptions(start_angular_velocity=w0), samples=120)
    r_ref, w_ref = q_space_reference(LONG_TURN, t, r0, rg, w0)
    assert angle_deg(r_ref, traj.orientations).max() < 1e-3  # deg; measured 1.2e-4 (the forcing's hold)
    np.testing.assert_allclose(traj.angular_velocities, w_ref, atol=1e-4 * (1.0 + np.abs(w_ref).max()))
    rk = LONG_TURN.rollout(start_orientation=r0, goal_orientation=rg, options=RolloutOptions(start_angular_velocity=w0), samples=120,
                           method="rk")
    assert angle_deg(r_ref, rk.orientations).max() < 1e-6  # measured 1.2e-8-1.6e-8 deg
    np.testing.assert_allclose(rk.angular_velocities, w_ref, atol=1e-7)  # measured 7e-9 rad/s


def test_orientation_rollout_refuses_kinds_it_does_not_integrate():
    """It applied Ude's dynamics to a log_quaternion model (and its "rk" took the matrix path)."""
    from drake_dmp.dmp.orientation import orientation_rollout
    from drake_dmp.dmp.phase import tau_for
    from drake_dmp.dmp.translation import Integration

    o = LONG_TURN.orientation
    t = np.linspace(0.0, LONG_TURN.duration, 20)
    for method in ("etd", "rk"):
        with pytest.raises(ParameterError, match=r"orientation\.kind='log_quaternion'"):
            orientation_rollout(o, t, tau_for(t[-1], LONG_TURN.phase_horizon), (o.start, o.goal, np.zeros(3)),
                                Integration(method))
