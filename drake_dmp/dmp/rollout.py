"""Regenerating a motion from a learned model (thesis 2.11-2.13, 2.19-2.23).

Time base: ``tau = duration / H`` and the closed-form phase ``x(t) = exp(-alpha_x t / tau)``
(2.5), so the forcing term is a *known function of time* and is evaluated in one vectorised
call on the whole (sub)step grid.

Translation (state ``z = (y - g, v)`` per dimension, linear and time-invariant):

``"exact"`` (default)
    ``z' = A z + B F(t) / tau^2`` is integrated exactly per step with the matrix exponential of
    the augmented system, ``F`` held piecewise-quadratic through its values at each step's
    ends and midpoint; the linear recursion runs as an IIR filter (vectorised over dimensions
    and samples); ``substeps`` refine the hold.
``"thesis"``
    2.12/2.13: ``a_i = acc(y_{i-1}, v_{i-1}, F_{i-1})``, ``v_i = v_{i-1} + a_i dt``,
    ``y_i = y_{i-1} + v_i dt`` (semi-implicit Euler), ``dt = duration / (samples - 1)``.
``"rk"``
    scipy ``solve_ivp`` (DOP853, rtol 1e-11): a high-accuracy reference.

Orientation ("matrix" and "quaternion" kinds):

``"rk4"`` (default)
    classical RK4 with substeps in exponential coordinates centred on the goal: the state is
    ``gamma = log(R_g R^T)`` itself (the error of 2.14) and ``omega``.  From
    ``E = R_g R^T = exp([gamma]x)`` and ``E' = -E [omega]x`` follows
    ``gamma' = -J_r(gamma)^{-1} omega`` with the right Jacobian of SO(3),
    ``J_r^{-1} = I + [gamma]x / 2 + (1 - (th/2) cot(th/2)) / th^2 [gamma]x^2``.  The
    rotation is rebuilt as ``R = exp(-[gamma]x) R_g``, so it stays on SO(3) to rounding.
    For the matrix kind ``gamma`` is re-wrapped into the ball of radius pi after every step,
    which is exactly the jump of the matrix log; the quaternion kind (Ude et al. 2014) keeps
    the continuous quaternion error, which may exceed pi.
``"thesis"``
    2.20/2.21/2.23: ``omega_i = omega_{i-1} + omega'_{i-1} dt``,
    ``R_i = exp(dt [omega_i]x) R_{i-1}`` (quaternion: ``q_i = exp(dt omega_i / 2) * q_{i-1}``).
``"rk"``
    ``solve_ivp`` directly on ``(R, omega)`` (or ``(q, omega)``) with ``R' = [omega]x R``: an
    independent reference.

The "axes" kind rolls its three 1-D Euler DMPs out with the translation methods.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.signal import lfilter

from ..errors import DemonstrationError, ParameterError, field_error
from . import dynamics, so3
from .phase import phase, tau_for

TRANSLATION_METHODS = ("exact", "thesis", "rk")
ORIENTATION_METHODS = ("rk4", "thesis", "rk")
DEFAULT_SUBSTEPS = {"exact": 1}
RK4_STEP = 0.25  # default RK4 substeps keep h * (fastest rate of the linear part) below this


def rollout(model, start=None, goal=None, start_orientation=None, goal_orientation=None,
            duration=None, samples=None, start_velocity=None, start_angular_velocity=None,
            method=None, substeps=None):
    """Roll ``model`` out; every argument defaults to the demonstration's own value.

    Orientations accept a 3x3 rotation matrix or a ``(w, x, y, z)`` quaternion.  The motion
    starts at rest unless ``start_velocity`` / ``start_angular_velocity`` are given.
    ``method`` is one of ``"exact"``/``"rk4"`` (defaults), ``"thesis"``, ``"rk"``; ``"exact"``
    and ``"rk4"`` name the same default for both parts.
    """
    from .model import Trajectory

    duration = model.duration if duration is None else _positive(duration, "duration")
    samples = model.n_samples if samples is None else _count(samples)
    substeps = None if substeps is None else _count(substeps, "substeps", 1)
    if method not in (None, "exact", "rk4", "thesis", "rk"):
        raise field_error(ParameterError, "method", method, "must be 'exact', 'rk4', 'thesis' or 'rk'")
    t = np.linspace(0.0, duration, samples)
    tau = tau_for(duration, model.phase_horizon)
    out = Trajectory(t=t)
    if model.translation is not None:
        p = model.translation
        y0 = p.start if start is None else _vector(start, p.dim, "start")
        g = p.goal if goal is None else _vector(goal, p.dim, "goal")
        v0 = np.zeros(p.dim) if start_velocity is None else _vector(start_velocity, p.dim, "start_velocity")
        tmethod = "exact" if method in (None, "exact", "rk4") else method
        S, b = p.scaling_terms(y0, g)
        out.positions, out.velocities, out.accelerations = translation_rollout(
            p, t, tau, y0, g, v0, S, b, tmethod, substeps)
        out.position_columns = tuple(p.columns)
    elif start is not None or goal is not None:
        raise field_error(ParameterError, "goal" if goal is not None else "start", goal if goal is not None
                          else start, "the model has no translation part")
    if model.orientation is not None:
        o = model.orientation
        r0 = o.start if start_orientation is None else as_rotation(start_orientation, "start_orientation")
        rg = o.goal if goal_orientation is None else as_rotation(goal_orientation, "goal_orientation")
        w0 = np.zeros(3) if start_angular_velocity is None else _vector(
            start_angular_velocity, 3, "start_angular_velocity")
        omethod = "rk4" if method in (None, "exact", "rk4") else method
        if o.kind == "axes":
            out.orientations, out.angular_velocities = _axes_rollout(o, t, tau, r0, rg, w0, omethod, substeps)
        else:
            out.orientations, out.angular_velocities = orientation_rollout(
                o, t, tau, r0, rg, w0, omethod, substeps)
    elif start_orientation is not None or goal_orientation is not None:
        name = "goal_orientation" if goal_orientation is not None else "start_orientation"
        raise field_error(ParameterError, name, "given", "the model has no orientation part")
    return out


# ---- argument checks ----------------------------------------------------------------------
def _positive(value, name: str) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise field_error(ParameterError, name, value, "must be a number")
    if not (math.isfinite(value) and value > 0):
        raise field_error(ParameterError, name, value, "must be positive and finite")
    return value


def _count(value, name: str = "samples", minimum: int = 2) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise field_error(ParameterError, name, value, f"must be an integer >= {minimum}")
    return int(value)


def _vector(value, dim: int, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.size != dim:
        raise field_error(ParameterError, name, list(arr), f"needs {dim} values")
    if not np.all(np.isfinite(arr)):
        raise field_error(ParameterError, name, list(arr), "must be finite")
    return arr


def as_rotation(value, name: str) -> np.ndarray:
    """A 3x3 rotation matrix from a matrix or a ``(w, x, y, z)`` quaternion (ParameterError if not)."""
    arr = np.asarray(value, dtype=float)
    try:
        if arr.shape == (4,):
            return so3.quat_to_matrix(so3.check_quaternions(arr, name))
        if arr.shape == (3, 3):
            return so3.check_rotations(arr, name)
    except DemonstrationError as exc:  # the shared checks raise DemonstrationError: re-type it
        raise ParameterError(str(exc)) from None
    raise field_error(ParameterError, name, arr.shape, "must be a 3x3 rotation matrix or a (w,x,y,z) quaternion")


# ---- translation --------------------------------------------------------------------------
def _grid(t: np.ndarray, substeps: int) -> np.ndarray:
    m = (len(t) - 1) * substeps
    return np.linspace(t[0], t[-1], m + 1)


def _linear_coefficients(tau, gains) -> tuple[float, float, float]:
    """``a = -k (y - g) - d v + u F``: the coefficients of :func:`.dynamics.transformation_acceleration`.

    The transformation system is affine in ``(g - y, v, F)``; probing the one formula with unit
    inputs gives the matrix of the linear system without writing the formula a second time.
    """
    def acc(e, v, f):
        return float(dynamics.transformation_acceleration(e, v, f, tau, gains.alpha_y_dot, gains.alpha_y))

    return acc(1.0, 0.0, 0.0), -acc(0.0, 1.0, 0.0), acc(0.0, 0.0, 1.0)


def _expm(m: np.ndarray) -> np.ndarray:
    """Matrix exponential of a small matrix: scaling and squaring of an 18-term Taylor series."""
    norm = float(np.abs(m).sum(axis=1).max())
    squarings = max(0, int(np.ceil(np.log2(norm / 0.25))) if norm > 0.25 else 0)
    a = m / 2.0**squarings
    term = np.eye(len(m))
    out = term.copy()
    for i in range(1, 18):
        term = term @ a / i
        out += term
    for _ in range(squarings):
        out = out @ out
    return out


def linear_recursion(phi: np.ndarray, z0: np.ndarray, drive: np.ndarray) -> np.ndarray:
    """``z_{k+1} = phi z_k + drive_k`` for a 2x2 ``phi``, vectorised: ``z0 (2, D)``, ``drive (M, 2, D)``.

    The recursion is a second-order IIR filter per state component (``(qI - phi)^-1`` by its
    adjugate over ``det(qI - phi)``), run by :func:`scipy.signal.lfilter` with ``z0`` injected
    as the first input sample.  Returns ``(M + 1, 2, D)``.
    """
    m = drive.shape[0]
    c = np.zeros((m + 2,) + drive.shape[1:])
    c[0], c[1:m + 1] = z0, drive
    a = [1.0, -(phi[0, 0] + phi[1, 1]), phi[0, 0] * phi[1, 1] - phi[0, 1] * phi[1, 0]]
    z = np.empty((m + 2,) + drive.shape[1:])
    z[:, 0] = lfilter([0.0, 1.0, -phi[1, 1]], a, c[:, 0], axis=0) + lfilter([0.0, 0.0, phi[0, 1]], a, c[:, 1], axis=0)
    z[:, 1] = lfilter([0.0, 0.0, phi[1, 0]], a, c[:, 0], axis=0) + lfilter([0.0, 1.0, -phi[0, 0]], a, c[:, 1], axis=0)
    return z[1:]


def translation_rollout(p, t, tau, y0, g, v0, S, b, method="exact", substeps=None):
    """``(y, v, a)`` of a :class:`TranslationDmp` on times ``t`` (uniform)."""
    gains = p.gains
    c, h = p.basis.centers, p.basis.widths

    def force(times):
        return dynamics.forcing(phase(times, tau, gains.alpha_x), p.weights, c, h, S, b)

    z0 = np.stack([y0 - g, v0])
    kk, dd, uu = _linear_coefficients(tau, gains)
    if method == "exact":
        n_sub = substeps or DEFAULT_SUBSTEPS["exact"]
        tf = _grid(t, n_sub)
        step = tf[1] - tf[0]
        # the forcing's contribution to the acceleration at the steps and their midpoints
        u = uu * force(np.linspace(tf[0], tf[-1], 2 * len(tf) - 1))
        u0, um, u1 = u[:-2:2], u[1::2], u[2::2]
        # piecewise-quadratic hold through the three values: u(s) = u0 + b1 s + b2 s^2
        b1 = (4.0 * um - 3.0 * u0 - u1) / step
        b2 = 2.0 * (u0 - 2.0 * um + u1) / step**2
        aug = np.zeros((5, 5))  # state (y - g, v, u, du, ddu), the hold's third derivative is 0
        aug[:2, :2] = [[0.0, 1.0], [-kk, -dd]]
        aug[1, 2] = aug[2, 3] = aug[3, 4] = 1.0
        e = _expm(aug * step)
        phi, gu = e[:2, :2], e[:2, 2:]
        drive = (gu[None, :, 0, None] * u0[:, None] + gu[None, :, 1, None] * b1[:, None]
                 + gu[None, :, 2, None] * (2.0 * b2[:, None]))
        z = linear_recursion(phi, z0, drive)[::n_sub]
        y, v = z[:, 0] + g, z[:, 1]
    elif method == "thesis":
        # 2.12/2.13 (semi-implicit Euler), a linear map of (y - g, v) per step:
        # v_i = v + dt a(y, v, F),  y_i = y + dt v_i
        dt = t[1] - t[0]
        u = uu * force(t)
        phi = np.array([[1.0 - kk * dt * dt, dt * (1.0 - dd * dt)], [-kk * dt, 1.0 - dd * dt]])
        drive = np.stack([dt * dt * u[:-1], dt * u[:-1]], 1)
        z = linear_recursion(phi, z0, drive)
        y, v = z[:, 0] + g, z[:, 1]
    elif method == "rk":
        dim = p.dim

        def rhs(time, s):
            f = force(np.array([time]))[0]
            acc = dynamics.transformation_acceleration(g - s[:dim], s[dim:], f, tau, gains.alpha_y_dot,
                                                       gains.alpha_y)
            return np.concatenate([s[dim:], acc])

        sol = solve_ivp(rhs, (t[0], t[-1]), np.concatenate([y0, v0]), method="DOP853", t_eval=t,
                        rtol=1e-11, atol=1e-12)
        y, v = sol.y[:dim].T, sol.y[dim:].T
    else:
        raise field_error(ParameterError, "method", method, f"translation methods are {TRANSLATION_METHODS}")
    acc = dynamics.transformation_acceleration(g - y, v, force(t), tau, gains.alpha_y_dot, gains.alpha_y)
    return y, v, acc


# ---- orientation --------------------------------------------------------------------------
def _initial_error(o, r0, rg) -> np.ndarray:
    if o.kind == "quaternion":
        q0 = so3.matrix_to_quat(r0)
        qg = so3.matrix_to_quat(rg)
        qg = qg if qg @ q0 >= 0 else -qg
        return so3.quat_log(so3.quat_multiply(qg, so3.quat_conjugate(q0)), shortest=False)
    return so3.rotation_error(rg, r0)


def _rk4_substeps(dt: float, kk: float, dd: float) -> int:
    """Substeps so that ``h * lambda_max <= RK4_STEP`` (RK4 is stable below 2.78, accurate well below)."""
    disc = dd * dd - 4.0 * kk
    rate = 0.5 * (dd + math.sqrt(disc)) if disc >= 0 else math.sqrt(kk)
    return max(1, math.ceil(dt * rate / RK4_STEP))


def orientation_rollout(o, t, tau, r0, rg, w0, method="rk4", substeps=None):
    """``(R (T,3,3), omega (T,3))`` of a matrix or quaternion :class:`OrientationDmp`."""
    gains = o.gains
    d = gains.alpha_y_dot
    S, b = o.scaling_terms(r0, rg)

    def force(times):
        return dynamics.forcing(phase(times, tau, gains.alpha_x), o.weights, o.basis.centers,
                                o.basis.widths, S, b)

    wrap = o.kind == "matrix"
    if method == "rk4":
        kk, dd, uu = _linear_coefficients(tau, gains)  # omega' = kk gamma - dd omega + uu F
        n_sub = substeps or _rk4_substeps(t[1] - t[0], kk, dd)
        tf = _grid(t, n_sub)
        step = tf[1] - tf[0]
        u = (uu * force(np.linspace(tf[0], tf[-1], 2 * len(tf) - 1))).tolist()  # steps and midpoints
        gam = _rk4_gamma(_initial_error(o, r0, rg).tolist(), list(map(float, w0)), u, step, kk, dd,
                         wrap)[::n_sub]
        gamma, omega = gam[:, :3], gam[:, 3:]
        r = so3.exp_so3(-gamma) @ rg
        return r, omega
    if method == "thesis":
        dt = t[1] - t[0]
        f = force(t)
        r = np.empty((len(t), 3, 3))
        omega = np.empty((len(t), 3))
        r[0], omega[0] = r0, w0
        q = so3.matrix_to_quat(r0)
        qg = so3.matrix_to_quat(rg)
        qg = qg if qg @ q >= 0 else -qg
        quats = np.empty((len(t), 4))
        quats[0] = q
        for i in range(1, len(t)):
            if wrap:
                err = so3.rotation_error(rg, r[i - 1])
            else:
                err = so3.quat_log(so3.quat_multiply(qg, so3.quat_conjugate(q)), shortest=False)
            acc = dynamics.transformation_acceleration(err, omega[i - 1], f[i - 1], tau, d, gains.alpha_y)
            omega[i] = omega[i - 1] + acc * dt
            if wrap:
                r[i] = so3.exp_so3(dt * omega[i]) @ r[i - 1]
            else:
                q = so3.quat_multiply(so3.quat_exp(dt * omega[i]), q)
                q /= np.linalg.norm(q)
                quats[i] = q
        if not wrap:
            r[1:] = so3.quat_to_matrix(quats[1:])
        return r, omega
    if method == "rk":
        return _rk_reference(o, t, tau, r0, rg, w0, force)
    raise field_error(ParameterError, "method", method, f"orientation methods are {ORIENTATION_METHODS}")


def _rk4_gamma(gamma, omega, u, h, kk, dd, wrap):
    """Fixed-step RK4 on ``(gamma, omega)`` in plain floats (see the module doc).

    ``u`` holds the forcing's acceleration at every step and midpoint (``2 n + 1`` rows).  Per
    stage: ``gamma' = -(w + gamma x w / 2 + c(|gamma|) gamma x (gamma x w))`` with
    ``c = (1 - (th/2) cot(th/2)) / th^2`` (series near 0, finite up to 2 pi) and
    ``omega' = kk gamma - dd omega + u``.  Written out in scalars: a numpy call on a 3-vector
    costs more than the arithmetic.
    """
    sqrt, cos, sin, pi = math.sqrt, math.cos, math.sin, math.pi

    def rhs(g0, g1, g2, w0, w1, w2, f):
        th2 = g0 * g0 + g1 * g1 + g2 * g2
        if th2 < 1e-6:
            c = 1.0 / 12.0 + th2 / 720.0
        else:
            half = 0.5 * sqrt(th2)
            c = (1.0 - half * cos(half) / sin(half)) / th2
        x0, x1, x2 = g1 * w2 - g2 * w1, g2 * w0 - g0 * w2, g0 * w1 - g1 * w0
        return (-(w0 + 0.5 * x0 + c * (g1 * x2 - g2 * x1)),
                -(w1 + 0.5 * x1 + c * (g2 * x0 - g0 * x2)),
                -(w2 + 0.5 * x2 + c * (g0 * x1 - g1 * x0)),
                kk * g0 - dd * w0 + f[0], kk * g1 - dd * w1 + f[1], kk * g2 - dd * w2 + f[2])

    n = (len(u) - 1) // 2
    out = [None] * (n + 1)
    s0, s1, s2, s3, s4, s5 = tuple(gamma) + tuple(omega)
    out[0] = (s0, s1, s2, s3, s4, s5)
    h2, h6 = 0.5 * h, h / 6.0
    for i in range(n):
        fm = u[2 * i + 1]
        a0, a1, a2, a3, a4, a5 = rhs(s0, s1, s2, s3, s4, s5, u[2 * i])
        b0, b1, b2, b3, b4, b5 = rhs(s0 + h2 * a0, s1 + h2 * a1, s2 + h2 * a2, s3 + h2 * a3, s4 + h2 * a4,
                                     s5 + h2 * a5, fm)
        c0, c1, c2, c3, c4, c5 = rhs(s0 + h2 * b0, s1 + h2 * b1, s2 + h2 * b2, s3 + h2 * b3, s4 + h2 * b4,
                                     s5 + h2 * b5, fm)
        d0, d1, d2, d3, d4, d5 = rhs(s0 + h * c0, s1 + h * c1, s2 + h * c2, s3 + h * c3, s4 + h * c4,
                                     s5 + h * c5, u[2 * i + 2])
        s0 += h6 * (a0 + 2.0 * (b0 + c0) + d0)
        s1 += h6 * (a1 + 2.0 * (b1 + c1) + d1)
        s2 += h6 * (a2 + 2.0 * (b2 + c2) + d2)
        s3 += h6 * (a3 + 2.0 * (b3 + c3) + d3)
        s4 += h6 * (a4 + 2.0 * (b4 + c4) + d4)
        s5 += h6 * (a5 + 2.0 * (b5 + c5) + d5)
        if wrap:
            th = sqrt(s0 * s0 + s1 * s1 + s2 * s2)
            if th > pi:  # the matrix log jumps to the antipode: same rotation, angle th - 2 pi
                k = 1.0 - 2.0 * pi / th
                s0, s1, s2 = s0 * k, s1 * k, s2 * k
        out[i + 1] = (s0, s1, s2, s3, s4, s5)
    return np.array(out, dtype=float)


def _rk_reference(o, t, tau, r0, rg, w0, force):
    gains = o.gains
    quat = o.kind == "quaternion"
    qg = so3.matrix_to_quat(rg)
    q0 = so3.matrix_to_quat(r0)
    qg = qg if qg @ q0 >= 0 else -qg

    def rhs(time, s):
        f = force(np.array([time]))[0]
        w = s[-3:]
        if quat:
            q = s[:4] / np.linalg.norm(s[:4])
            err = so3.quat_log(so3.quat_multiply(qg, so3.quat_conjugate(q)), shortest=False)
            dq = 0.5 * so3.quat_multiply(np.concatenate([[0.0], w]), q)
            head = dq
        else:
            r = s[:9].reshape(3, 3)
            err = so3.rotation_error(rg, r)
            head = (so3.hat(w) @ r).reshape(-1)
        acc = dynamics.transformation_acceleration(err, w, f, tau, gains.alpha_y_dot, gains.alpha_y)
        return np.concatenate([head, acc])

    s0 = np.concatenate([q0 if quat else r0.reshape(-1), w0])
    sol = solve_ivp(rhs, (t[0], t[-1]), s0, method="DOP853", t_eval=t, rtol=1e-11, atol=1e-12)
    if quat:
        r = so3.quat_to_matrix(sol.y[:4].T)
    else:
        u, _, vt = np.linalg.svd(sol.y[:9].T.reshape(-1, 3, 3))
        r = u @ vt  # nearest rotation (the ODE drifts off SO(3) by ~rtol)
    return r, sol.y[-3:].T


# ---- per-axis Euler -------------------------------------------------------------------------
def _near(angle: float, ref: float) -> float:
    """``angle + 2 pi n`` closest to ``ref``."""
    return angle + 2.0 * math.pi * round((ref - angle) / (2.0 * math.pi))


def _axes_rollout(o, t, tau, r0, rg, w0, method, substeps):
    tmethod = "exact" if method == "rk4" else method
    e0 = so3.matrix_to_euler_zyx(r0)
    eg = so3.matrix_to_euler_zyx(rg)
    rates0 = euler_rates_from_omega(e0, w0)
    angles, rates = [], []
    for j, axis in enumerate(o.axes):
        a0 = _near(float(e0[j]), float(axis.start[0]))
        ag = _near(float(eg[j]), a0 + float(axis.goal[0] - axis.start[0]))
        S, b = axis.scaling_terms([a0], [ag])
        y, v, _ = translation_rollout(axis, t, tau, np.array([a0]), np.array([ag]), np.array([rates0[j]]),
                                      S, b, tmethod, substeps)
        angles.append(y[:, 0])
        rates.append(v[:, 0])
    angles, rates = np.stack(angles, -1), np.stack(rates, -1)
    return so3.euler_zyx_to_matrix(angles), omega_from_euler_rates(angles, rates)


def omega_from_euler_rates(angles, rates) -> np.ndarray:
    """World-frame ``omega`` of ``R = Rz(a) Ry(b) Rx(c)``: ``a' z + b' Rz y + c' Rz Ry x``."""
    a, b = angles[..., 0], angles[..., 1]
    da, db, dc = rates[..., 0], rates[..., 1], rates[..., 2]
    return np.stack([-np.sin(a) * db + np.cos(a) * np.cos(b) * dc,
                     np.cos(a) * db + np.sin(a) * np.cos(b) * dc,
                     da - np.sin(b) * dc], -1)


def euler_rates_from_omega(angles, omega) -> np.ndarray:
    """Inverse of :func:`omega_from_euler_rates` (singular in gimbal lock: rates 0 there)."""
    a, b = float(angles[0]), float(angles[1])
    m = np.array([[0.0, -math.sin(a), math.cos(a) * math.cos(b)],
                  [0.0, math.cos(a), math.sin(a) * math.cos(b)],
                  [1.0, 0.0, -math.sin(b)]])
    if abs(math.cos(b)) < 1e-9:
        return np.zeros(3)
    return np.linalg.solve(m, np.asarray(omega, float))
