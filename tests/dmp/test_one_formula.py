"""One formula, one place: the shared step/rate/sign functions and their scalar fast paths."""

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from drake_dmp.dmp import dynamics, rotations, so3
from drake_dmp.dmp.translation import _thesis_map, linear_recursion

finite = st.floats(-3.0, 3.0)
vec3 = st.tuples(finite, finite, finite).map(np.array)
quat = st.tuples(finite, finite, finite, finite).map(np.array).filter(lambda q: np.linalg.norm(q) > 1e-3)
positive = st.floats(0.05, 5.0)


@given(quat, vec3)
def test_quat_rate_is_the_derivative_of_the_thesis_rotation_step(q, w):
    u = q / np.linalg.norm(q)
    h = 1e-6
    numeric = (so3.advance_quaternion(u, h * w) - u) / h
    np.testing.assert_allclose(so3.quat_rate(u, w), numeric, atol=1e-5)
    # both are the quaternion of dR/dt = [omega]x R, advance_rotation's step
    np.testing.assert_allclose(rotations.quat_to_matrix(so3.advance_quaternion(u, 0.3 * w)),
                               so3.advance_rotation(rotations.quat_to_matrix(u), 0.3 * w), atol=1e-12)


@given(finite, finite, finite, positive, positive, positive)
def test_affine_coefficients_reproduce_the_transformation_acceleration(e, v, f, tau, ady, ay):
    k, d, u = dynamics.affine_coefficients(tau, ady, ay)
    exact = dynamics.transformation_acceleration(e, v, f, tau, ady, ay)
    assert abs(k * e - d * v + u * f - exact) <= 1e-9 * max(1.0, abs(k * e), abs(d * v), abs(u * f))


@given(st.floats(1e-3, 0.05), positive)
def test_thesis_recursion_is_the_thesis_step_looped(dt, tau):
    kk, dd, uu = dynamics.affine_coefficients(tau, 25.0, 4.0)
    rng = np.random.default_rng(0)
    u = rng.normal(size=(20, 2))
    goal = np.array([0.5, -1.0])
    y, v = np.array([1.0, 2.0]), np.array([0.1, -0.3])
    phi, gain = _thesis_map(kk, dd, dt)
    z = linear_recursion(phi, np.stack([y - goal, v]), gain[None, :, None] * u[:-1, None, :])
    for i in range(1, len(u)):
        a = dynamics.transformation_acceleration(goal - y, v, u[i - 1] / uu, tau, 25.0, 4.0)
        y, v = dynamics.thesis_step(y, v, a, dt)
        np.testing.assert_allclose(z[i, 0] + goal, y, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(z[i, 1], v, rtol=1e-9, atol=1e-9)


@given(quat, quat, quat)
def test_goal_quaternion_picks_a_sign_only(q0, qg, turn):
    q0, qg, turn = (x / np.linalg.norm(x) for x in (q0, qg, turn))
    assume(abs(turn[0]) > 1e-9)
    short = so3.goal_quaternion(q0, qg)
    assert short @ q0 >= 0 and abs(abs(short @ qg) - 1.0) < 1e-12  # the shortest way round
    np.testing.assert_array_equal(so3.goal_quaternion(q0, qg, np.abs(turn)), short)  # turn <= half: same
    long = so3.goal_quaternion(q0, qg, -np.abs(turn))  # a demonstrated turn beyond a half turn
    assert abs(abs(long @ qg) - 1.0) < 1e-12
    assert so3.relative_quaternion(long, q0) @ -np.abs(turn) >= 0  # nearest to it on S^3


turn_vec = st.tuples(finite, finite, finite).map(np.array).map(
    lambda v: v * min(1.0, 6.2 / max(np.linalg.norm(v), 1e-12)))  # |gamma| < 2 pi, where c is finite


@given(turn_vec, vec3, st.floats(1e-4, 1e-2))
def test_scalar_jr_inverse_copies_equal_log_error_rate(gamma, w, h):
    """The plain-float loops of orientation.py inline c(|gamma|) of J_r^-1 (for speed): pinned here to
    so3.log_error_rate, the vectorised formula."""
    from drake_dmp.dmp import orientation

    e = -gamma  # _etd_gamma's state: its row 0 holds n = J_r^-1(gamma) omega... in e: e' = omega + n
    z, _ = orientation._etd_gamma(tuple(e) + tuple(w), [(0.0,) * 6], (0.0,) * 14, lambda k, s: s, False)
    np.testing.assert_allclose(z[0, 6:], -so3.log_error_rate(gamma, w) - w, atol=1e-9 * (1 + np.abs(w).max()))
    kk, dd = 2.0, 0.5  # one RK4 step of _rk4_gamma against RK4 written with log_error_rate
    u = [[0.1, -0.2, 0.3]] * 3

    def rhs(s):
        return np.concatenate([so3.log_error_rate(s[:3], s[3:]), kk * s[:3] - dd * s[3:] + u[0]])

    s0 = np.concatenate([gamma, w])
    k1 = rhs(s0)
    k2 = rhs(s0 + h / 2 * k1)
    k3 = rhs(s0 + h / 2 * k2)
    k4 = rhs(s0 + h * k3)
    ref = s0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assume(np.linalg.norm(ref[:3]) < 6.25 and np.linalg.norm((s0 + h * k3)[:3]) < 6.25)
    out = orientation._rk4_gamma(list(gamma), list(w), u, h, kk, dd, False)[1]
    np.testing.assert_allclose(out, ref, atol=1e-9 * (1 + np.abs(s0).max()))


@given(st.lists(st.floats(-10.0, 10.0), min_size=1, max_size=6), st.lists(st.floats(1e-3, 10.0), min_size=1, max_size=6))
def test_lwr_ratio_is_2_28_and_finite_where_no_data(num, den):
    """The one 2.28 ratio LWR and the global regression's prior share."""
    from drake_dmp.dmp import lwr

    n = min(len(num), len(den))
    num, den = np.array(num[:n])[:, None], np.array(den[:n])[:, None]
    np.testing.assert_allclose(lwr.lwr_ratio(num, den, lwr.RIDGE), num / den, rtol=1e-7)  # ridge 1e-12 x 1e4
    empty = lwr.lwr_ratio(np.zeros((2, 1)), np.zeros((2, 1)), lwr.RIDGE)  # a basis that sees no sample
    assert np.all(empty == 0.0)
