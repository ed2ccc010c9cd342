"""The rotation formulas of the orientation DMPs: thesis 2.14 and A.7-A.9, Ude et al. 2014,
Koutras & Doulgeri 2020.

Rotation vectors ``w = theta n``; quaternions ``(w, x, y, z)``; Euler ZYX
``R = Rz(alpha) Ry(beta) Rx(gamma)`` (A.5).  Conversions live in :mod:`.rotations` (scipy).
The one-sample functions here are written in plain floats: the integrators and the Drake
systems call them once per step, where one scipy call costs about a hundred times more.
"""

from __future__ import annotations

import math

import numpy as np


def _log_rotation(e: np.ndarray) -> np.ndarray:
    """The rotation vector of one matrix ``e`` in plain floats (A.16/A.17, stable near 0 and pi)."""
    m = e.tolist()
    c = max(-1.0, min(1.0, 0.5 * (m[0][0] + m[1][1] + m[2][2] - 1.0)))
    s = (0.5 * (m[2][1] - m[1][2]), 0.5 * (m[0][2] - m[2][0]), 0.5 * (m[1][0] - m[0][1]))  # sin(theta) n
    theta = math.atan2(math.sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]), c)
    if c >= -0.9:
        k = 1.0 + theta * theta / 6.0 if theta < 1e-4 else theta / math.sin(theta)
        return np.array([k * s[0], k * s[1], k * s[2]])
    # near pi sin(theta) vanishes: the axis from (e + e^T) / 2 - c I = (1 - c) n n^T, its largest column
    i = max(range(3), key=lambda j: m[j][j])
    col = [0.5 * (m[j][i] + m[i][j]) - (c if j == i else 0.0) for j in range(3)]
    k = theta / math.sqrt(max(col[i] * (1.0 - c), 1e-300))
    k = -k if col[0] * s[0] + col[1] * s[1] + col[2] * s[2] < 0.0 else k
    return np.array([k * col[0], k * col[1], k * col[2]])


def rotation_error(r_goal, r) -> np.ndarray:
    """``gamma = log(R_g R^T)`` (2.14), the rotation vector from ``R`` to ``R_g`` (``|gamma| <= pi``).

    Parameters
    ----------
    r_goal, r : array_like, shape (..., 3, 3)
        Rotation matrices (broadcast against each other).

    Returns
    -------
    ndarray, shape (..., 3)
    """
    r_goal, r = np.asarray(r_goal, dtype=float), np.asarray(r, dtype=float)
    e = r_goal @ np.swapaxes(r, -1, -2)
    return _log_rotation(e) if e.shape == (3, 3) else _log_rotations(e)


def _log_rotations(e: np.ndarray) -> np.ndarray:
    """:func:`_log_rotation` of ``(..., 3, 3)`` arrays: scipy's ``as_rotvec`` is 8x slower on a fit's series."""
    c = np.clip(0.5 * (np.trace(e, axis1=-2, axis2=-1) - 1.0), -1.0, 1.0)
    s = 0.5 * np.stack([e[..., 2, 1] - e[..., 1, 2], e[..., 0, 2] - e[..., 2, 0], e[..., 1, 0] - e[..., 0, 1]], -1)
    theta = np.arctan2(np.linalg.norm(s, axis=-1), c)
    tiny = theta < 1e-4
    out = np.where(tiny, 1.0 + theta * theta / 6.0, theta / np.where(tiny, 1.0, np.sin(theta)))[..., None] * s
    near_pi = c < -0.9  # sin(theta) vanishes: the one-sample formula's axis from the symmetric part
    if np.any(near_pi):
        out[near_pi] = [_log_rotation(m) for m in e[near_pi]]
    return out


def matrix_to_euler_zyx(r, lock_tol: float = 1e-9) -> np.ndarray:
    """A.7-A.9: rotation matrices ``(..., 3, 3)`` -> ``(alpha, beta, gamma)`` ``(..., 3)``.

    Regular case (A.7): ``alpha = atan2(R21, R11)``, ``beta = asin(-R31)``,
    ``gamma = atan2(R32, R33)``.  In gimbal lock (``beta = +-pi/2``, A.8/A.9) only
    ``gamma -+ alpha`` is defined and ``alpha = 0`` is chosen (scipy's ``as_euler`` sets the
    third angle to zero there instead, and warns).
    """
    r = np.asarray(r, dtype=float)
    beta = np.arcsin(np.clip(-r[..., 2, 0], -1.0, 1.0))
    lock = np.hypot(r[..., 0, 0], r[..., 1, 0]) < lock_tol
    alpha = np.where(lock, 0.0, np.arctan2(r[..., 1, 0], r[..., 0, 0]))
    gamma = np.where(lock, np.arctan2(-r[..., 1, 2], r[..., 1, 1]), np.arctan2(r[..., 2, 1], r[..., 2, 2]))
    beta = np.where(lock, np.sign(-r[..., 2, 0]) * np.pi / 2, beta)
    return np.stack([alpha, beta, gamma], -1)


# ---- Ude et al. 2014: the quaternion error on S^3 and its rate ---------------------------------
def _product(a, b, c, d, e, f, g, h) -> tuple[float, float, float, float]:
    """The Hamilton product ``(a, b, c, d) * (e, f, g, h)`` in plain floats."""
    return (a * e - b * f - c * g - d * h, a * f + e * b + c * h - d * g,
            a * g + e * c + d * f - b * h, a * h + e * d + b * g - c * f)


def relative_quaternion(q_goal, q) -> np.ndarray:
    """``q_g * conj(q)`` of unit quaternions, its sign kept (the turn from ``q`` to ``q_g`` on S^3)."""
    q_goal, q = np.asarray(q_goal, dtype=float), np.asarray(q, dtype=float)
    if q_goal.shape == (4,) and q.shape == (4,):
        return np.array(_product(*q_goal.tolist(), q[0], -q[1], -q[2], -q[3]))
    # the same product on component arrays: scipy's Rotation product costs 0.9 ms for a fit's series
    return np.stack(_product(*np.moveaxis(q_goal, -1, 0), q[..., 0], -q[..., 1], -q[..., 2], -q[..., 3]), -1)


def quat_error(q_goal, q) -> np.ndarray:
    """Ude et al.'s orientation error ``2 log(q_g * conj(q))`` on S^3, ``|error|`` up to ``2 pi``.

    ``q`` need not be normalised.  Unlike the matrix log this keeps the quaternion's sign, so a
    movement demonstrated beyond a half turn keeps its way round.  ``(..., 4) -> (..., 3)``.
    """
    q = np.asarray(q, dtype=float)
    if q.shape == (4,) and np.shape(q_goal) == (4,):  # one pair: plain floats (the integrators' hot loop)
        e, f, g, h = q.tolist()
        n = math.sqrt(e * e + f * f + g * g + h * h)
        w, x, y, z = _product(*np.asarray(q_goal, dtype=float).tolist(), e / n, -f / n, -g / n, -h / n)
        nv = math.sqrt(x * x + y * y + z * z)
        k = 2.0 if nv < 1e-12 else 2.0 * math.atan2(nv, w) / nv
        return np.array([k * x, k * y, k * z])
    p = relative_quaternion(q_goal, q / np.linalg.norm(q, axis=-1, keepdims=True))
    nv = np.linalg.norm(p[..., 1:], axis=-1, keepdims=True)
    small = nv < 1e-12
    return np.where(small, 2.0, 2.0 * np.arctan2(nv, p[..., :1]) / np.where(small, 1.0, nv)) * p[..., 1:]


def quat_rate(q, w) -> np.ndarray:
    """``dq/dt = 1/2 [0, omega] * q`` for one ``q`` (4,) and world ``omega`` (3,): ``dR/dt = [omega]x R``."""
    return 0.5 * np.array(_product(0.0, *np.asarray(w, dtype=float).tolist(), *np.asarray(q, dtype=float).tolist()))


def goal_quaternion(q0, qg, turn=None) -> np.ndarray:
    """The sign of the goal quaternion ``q_g`` for a movement starting at ``q0`` (Ude et al. 2014).

    ``q_g`` and ``-q_g`` are the same rotation, reached by turning opposite ways round.  ``turn``
    is the demonstrated turn ``q_gd * conj(q_0d)`` or ``None``.  Up to a half turn (``turn_w >= 0``)
    or unknown: ``q_g . q0 >= 0``, the shortest way.  Beyond a half turn: the sign whose turn
    ``q_g * conj(q0)`` is nearest the demonstrated one, so a goal near the demonstrated goal is
    reached the same long way round.
    """
    q0, qg = np.asarray(q0, dtype=float), np.asarray(qg, dtype=float)
    if turn is not None and turn[0] < 0.0:
        side = float(relative_quaternion(qg, q0) @ np.asarray(turn, dtype=float))
    else:
        side = float(qg @ q0)
    return qg if side >= 0.0 else -qg


# ---- integrator steps (2.23): one sample each -------------------------------------------------
def advance_rotation(r, dphi) -> np.ndarray:
    """``exp([dphi]x) R`` (Rodrigues, A.15), the rotation step of 2.23 with ``dphi = dt omega``."""
    x, y, z = np.asarray(dphi, dtype=float).tolist()
    th2 = x * x + y * y + z * z
    if th2 < 1e-8:
        a, b = 1.0 - th2 / 6.0, 0.5 - th2 / 24.0
    else:
        theta = math.sqrt(th2)
        a, b = math.sin(theta) / theta, (1.0 - math.cos(theta)) / th2
    step = np.array([[1.0 - b * (y * y + z * z), b * x * y - a * z, b * x * z + a * y],
                     [b * x * y + a * z, 1.0 - b * (x * x + z * z), b * y * z - a * x],
                     [b * x * z - a * y, b * y * z + a * x, 1.0 - b * (x * x + y * y)]])
    return step @ np.asarray(r, dtype=float)


def advance_quaternion(q, dphi) -> np.ndarray:
    """``exp(dphi / 2) * q``, normalised: 2.23 on S^3 (Ude et al. 2014), keeping the sign's path."""
    x, y, z = np.asarray(dphi, dtype=float).tolist()
    th = math.sqrt(x * x + y * y + z * z)
    k = 0.5 - th * th / 48.0 if th < 1e-8 else math.sin(0.5 * th) / th
    out = _product(math.cos(0.5 * th), k * x, k * y, k * z, *np.asarray(q, dtype=float).tolist())
    n = math.sqrt(sum(v * v for v in out))
    return np.array([v / n for v in out])


# ---- the right Jacobian of SO(3): rates of the log error (Koutras & Doulgeri 2020) --------------
def _jacobian_coefficients(theta2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(a, b, c)`` of ``J_r = I - a [g]x + b [g]x^2`` and ``J_r^-1 = I + [g]x / 2 + c [g]x^2``.

    ``a = (1 - cos th) / th^2``, ``b = (th - sin th) / th^3``, ``c = (1 - (th/2) cot(th/2)) / th^2``
    (Taylor series below ``th^2 = 1e-6``); ``c`` is finite below ``th = 2 pi``, where ``J_r`` is
    singular (a full turn).
    """
    small = theta2 < 1e-6
    t2 = np.where(small, 1.0, theta2)
    th = np.sqrt(t2)
    half = 0.5 * th
    a = np.where(small, 0.5 - theta2 / 24.0, (1.0 - np.cos(th)) / t2)
    b = np.where(small, 1.0 / 6.0 - theta2 / 120.0, (th - np.sin(th)) / (t2 * th))
    c = np.where(small, 1.0 / 12.0 + theta2 / 720.0, (1.0 - half / np.tan(half)) / t2)
    return a, b, c


def log_error_rate(gamma, omega) -> np.ndarray:
    """``d gamma / dt = -J_r(gamma)^-1 omega``: the rate of the error ``gamma`` (2.14 or Ude's)
    of a rotation turning at world ``omega`` towards a fixed goal; ``(..., 3)``."""
    g = np.asarray(gamma, dtype=float)
    w = np.asarray(omega, dtype=float)
    _, _, c = _jacobian_coefficients(np.sum(g * g, axis=-1))
    gw = np.cross(g, w)
    return -(w + 0.5 * gw + c[..., None] * np.cross(g, gw))


def omega_from_log_error_rate(gamma, gamma_dot) -> np.ndarray:
    """The inverse of :func:`log_error_rate`: ``omega = -J_r(gamma) gamma'``; ``(..., 3)``."""
    g = np.asarray(gamma, dtype=float)
    v = np.asarray(gamma_dot, dtype=float)
    a, b, _ = _jacobian_coefficients(np.sum(g * g, axis=-1))
    gv = np.cross(g, v)
    return -(v - a[..., None] * gv + b[..., None] * np.cross(g, gv))
