"""The orientation rollout's exponential integrator ("etd", the default) against references."""

import math
from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from drake_dmp.cli import ROLLOUT_METHODS, main
from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import orientation, rotations, so3, translation
from drake_dmp.dmp.learn import fit
from drake_dmp.dmp.rollout import METHODS, RolloutOptions, rollout
from drake_dmp.errors import ParameterError

unit = st.floats(-1.0, 1.0)
axis = st.tuples(unit, unit, unit).filter(lambda v: 0.1 < np.linalg.norm(v))
AXIS = np.array([0.0, 0.6, 0.8])


@cache
def model(kind: str):
    return fit(thesis_demo("euler_nonlinear", 200), rotation_basis=30, orientation=kind)


@cache
def long_turn_model():
    """Learned from a 300 deg minimum-jerk turn: goals near it are reached the long way round."""
    t = np.linspace(0.0, 2.0, 200)
    s = t / 2.0
    angle = np.radians(300.0) * (10 * s**3 - 15 * s**4 + 6 * s**5)
    r = Rotation.from_rotvec(angle[:, None] * AXIS).as_matrix() @ Rotation.from_euler("ZYX", [0.3, -0.2, 0.5]).as_matrix()
    return fit(Demonstration(t, None, r), orientation="quaternion")


@cache
def pose_model():
    p, r = thesis_demo("nonlinear", 200), thesis_demo("euler_nonlinear", 200)
    return fit(Demonstration(p.t, p.positions, orientations=r.orientations), n_basis=40, rotation_basis=40)


def angles(a, b) -> np.ndarray:
    return np.linalg.norm(so3.rotation_error(a, b), axis=-1)


@settings(max_examples=12, deadline=None)
@given(kind=st.sampled_from(["quaternion", "matrix"]), start=axis, goal=axis,
       turn=st.floats(0.2, 3.0), w0=st.tuples(unit, unit, unit), samples=st.sampled_from([150, 400]))
def test_etd_matches_the_solve_ivp_reference(kind, start, goal, turn, w0, samples):
    """Random starts, goals up to ~172 deg from them and start rates: the default stays on SO(3)
    and within 1e-5 rad of DOP853 (rtol 1e-11) on the whole motion."""
    m = model(kind)
    r0 = Rotation.from_rotvec(np.array(start)).as_matrix()
    g = np.array(goal) / np.linalg.norm(goal)
    rg = Rotation.from_rotvec(turn * g).as_matrix() @ r0
    kw = {"start_orientation": r0, "goal_orientation": rg, "options": RolloutOptions(start_angular_velocity=w0), "samples": samples}
    ref, etd = m.rollout(method="rk", **kw), m.rollout(**kw)
    assert angles(ref.orientations, etd.orientations).max() < 1e-5
    assert np.abs(ref.angular_velocities - etd.angular_velocities).max() < 1e-3 * (1 + np.abs(ref.angular_velocities).max())
    assert rotations.orthonormality_error(etd.orientations) < 1e-9


@pytest.mark.parametrize("degrees", [181.0, 250.0, 330.0])
def test_etd_follows_a_quaternion_turn_beyond_a_half_turn(degrees):
    """The quaternion kind's error is continuous (may exceed pi); the default keeps it so."""
    m = long_turn_model()
    r0 = m.orientation.start
    rg = Rotation.from_rotvec(np.radians(degrees) * AXIS).as_matrix() @ r0
    kw = {"goal_orientation": rg, "options": RolloutOptions(start_angular_velocity=[0.3, -0.2, 0.1])}
    ref, etd = m.rollout(method="rk", **kw), m.rollout(**kw)
    assert angles(ref.orientations, etd.orientations).max() < 1e-5
    q = etd.quaternions  # the way round is the long one, as demonstrated by the goal's turn
    travelled = np.linalg.norm(so3.quat_error(q[-1], q[0]))
    assert math.degrees(travelled) == pytest.approx(degrees, abs=0.5)


def test_etd_rewraps_the_matrix_error_like_rk4():
    """A matrix-kind goal just short of a half turn: gamma crosses pi and jumps to the antipode."""
    m = model("matrix")
    r0 = m.orientation.start
    rg = Rotation.from_rotvec((math.pi - 1e-3) * np.array([0.0, 0.0, 1.0])).as_matrix() @ r0
    kw = {"goal_orientation": rg, "options": RolloutOptions(start_angular_velocity=[0.0, 0.0, 2.0]), "samples": 300}
    etd, rk4 = m.rollout(**kw), m.rollout(method="rk4", **kw)
    assert angles(rk4.orientations, etd.orientations).max() < 1e-5
    assert angles(rg, etd.orientations[-1:])[0] < 0.05


@settings(max_examples=30, deadline=None)
@given(coef=st.lists(st.floats(-5.0, 5.0), min_size=5, max_size=5), e0=unit, v0=unit,
       dt=st.floats(1e-3, 2e-2))
def test_etd_gains_are_exact_for_a_quartic_nonlinear_input(coef, e0, v0, dt):
    """``Phi z_k + sum_j A_j n(t_k - j h)`` is the exact step of ``e' = v + n(t)`` for a degree-4 ``n``."""
    kk, dd = 2500.0, 125.0
    prop = translation.exact_propagator(kk, dd, dt, nonlinear=orientation.ETD_ORDER)
    g = orientation._etd_gains(prop, dt)
    phi, a, b = np.reshape(g[:4], (2, 2)), g[4:9], g[9:14]

    def n(t):
        return np.polyval(coef, t / 0.02)

    t0 = 4 * dt
    step = phi @ [e0, v0] + [sum(a[j] * n(t0 - j * dt) for j in range(5)), sum(b[j] * n(t0 - j * dt) for j in range(5))]
    ref = solve_ivp(lambda t, z: [z[1] + n(t), -kk * z[0] - dd * z[1]], (t0, t0 + dt), [e0, v0],
                    method="DOP853", rtol=1e-12, atol=1e-13).y[:, -1]
    np.testing.assert_allclose(step, ref, atol=1e-9 * (1 + np.abs(coef).sum()))


def test_pose_rollout_shares_the_forcing_without_changing_either_part():
    m = pose_model()
    traj = m.rollout(samples=300, options=RolloutOptions(start_angular_velocity=[0.2, 0.0, -0.1]))
    t = traj.t
    from drake_dmp.dmp.phase import tau_for

    tau = tau_for(m.duration, m.phase_horizon)
    p, o = m.translation, m.orientation
    S, b = p.scaling_terms(p.start, p.goal)
    y, _, a = translation.translation_rollout(p, t, tau, (p.start, p.goal, np.zeros(3)), (S, b))
    r, w = orientation.orientation_rollout(o, t, tau, (o.start, o.goal, np.array([0.2, 0.0, -0.1])))
    np.testing.assert_allclose(traj.positions, y, atol=1e-12)
    np.testing.assert_allclose(traj.accelerations, a, atol=1e-9 * np.abs(a).max())
    np.testing.assert_allclose(traj.orientations, r, atol=1e-12)
    np.testing.assert_allclose(traj.angular_velocities, w, atol=1e-10)


def test_method_names():
    m = pose_model()
    assert orientation.ORIENTATION_METHODS[0] == "etd"
    default = m.rollout(samples=100)
    for name in ("etd", "exact"):  # both name the default
        np.testing.assert_array_equal(m.rollout(samples=100, method=name).orientations, default.orientations)
    rk4 = m.rollout(samples=100, method="rk4")  # still selectable; same translation
    np.testing.assert_array_equal(rk4.positions, default.positions)
    assert angles(rk4.orientations, default.orientations).max() < 1e-5
    with pytest.raises(ParameterError, match="method"):
        rollout(m, method="euler")
    assert ROLLOUT_METHODS == METHODS[1:]  # drake-dmp rollout --method


def test_cli_rollout_method(tmp_path, capsys):
    model = pose_model().save(tmp_path / "m.json")
    for method in ("etd", "rk4"):
        assert main(["rollout", str(model), "-o", str(tmp_path / f"{method}.csv"), "--method", method]) == 0
    a, b = (np.loadtxt(tmp_path / f"{m}.csv", delimiter=",", skiprows=1) for m in ("etd", "rk4"))
    assert a.shape == b.shape and np.abs(a - b).max() < 1e-4
    with pytest.raises(SystemExit):
        main(["rollout", str(model), "-o", str(tmp_path / "x.csv"), "--method", "euler"])


@settings(max_examples=25, deadline=None)
@given(coef=st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6), nodes=st.integers(6, 40),
       stride=st.integers(1, 9))
def test_refine_uniform_keeps_the_nodes_and_is_exact_for_quintics(coef, nodes, stride):
    """Degree-5 piecewise Lagrange: any quintic is reproduced, the given samples are kept."""
    s = np.linspace(-1.0, 2.0, nodes)
    fine = np.linspace(-1.0, 2.0, stride * (nodes - 1) + 1)
    poly = np.polynomial.Polynomial(coef)
    values = np.stack([poly(s), 2.0 * poly(s)], axis=1)
    out = translation.refine_uniform(values, stride)
    np.testing.assert_array_equal(out[::stride], values)
    np.testing.assert_allclose(out[:, 0], poly(fine), atol=1e-10 * (1 + np.abs(coef).sum()))


def test_sparse_forcing_is_the_forcing_where_bases_are_wide_and_exact_where_narrow():
    """Wide bases (many fine steps per deviation): F on every k-th fine time, the rest interpolated,
    within (k h / sigma)^6 ~ 1e-7 of F itself (random weights: rougher than learned ones); bases narrower than FORCING_SPACING fine steps: every fine time."""
    from drake_dmp.dmp import basis, dynamics

    # n=20: sigma = 117 fine steps, so k <= 11, the largest divisor of 3184 = 16 * 199 is 8
    for n, samples, substeps, k_expected in ((20, 200, 8, 8), (100, 200, 1, 1)):
        c, h = basis.centers_and_widths(n, 1.0, 5.0)
        w = np.random.default_rng(n).normal(size=(n, 3)) * 100
        calls = []

        def force(times, w=w, c=c, h=h, calls=calls):
            calls.append(times.size)
            return dynamics.forcing(np.exp(-times / 0.2), w, c, h, np.eye(3))

        tf = np.linspace(0.0, 1.0, (samples - 1) * substeps + 1)
        sigma = 0.2 * basis.time_width(c, h, 1.0)
        out = orientation.sparse_forcing(force, tf, sigma)
        exact = force(translation.fine_times(tf))
        assert calls[0] == (2 * len(tf) - 2) // k_expected + 1
        np.testing.assert_allclose(out, exact, rtol=0, atol=1e-7 * np.abs(exact).max())
        if k_expected == 1:
            np.testing.assert_array_equal(out, exact)


def test_cached_propagator_is_read_only():
    prop = translation.exact_propagator(2500.0, 125.0, 0.002, nonlinear=orientation.ETD_ORDER)
    assert prop is translation.exact_propagator(2500, 125, 0.002, orientation.ETD_ORDER)
    with pytest.raises(ValueError):
        prop[0, 0] = 1.0
