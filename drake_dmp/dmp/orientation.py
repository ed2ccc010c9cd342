"""Orientation rollout integrators (thesis 2.20-2.23, Ude et al. 2014); see :mod:`.rollout`.

"etd" (default) and "rk4" integrate in exponential coordinates centred on the goal
(``gamma = log(R_g R^T)`` and ``omega``) with ``gamma' = -J_r(gamma)^{-1} omega``; "thesis" is
the update 2.21/2.23; "rk" is ``solve_ivp`` on ``(R, omega)`` or ``(q, omega)`` directly.  The
per-axis Euler kind rolls its three 1-D DMPs out with :func:`.translation.translation_rollout`.

"etd" is an exponential time-differencing integrator (Cox & Matthews 2002; the Adams-Bashforth
type, ETD-AB5; Hochbruck & Ostermann 2010 review the family).  With ``e = -gamma`` the system
splits into the translation's linear system plus a nonlinear term,
``e' = omega + n(e, omega)``, ``omega' = -kk e - dd omega + uu F(t)``, with
``n = J_r^{-1} omega - omega = -(e x omega) / 2 + c(|e|) e x (e x omega)``.  The linear part and
the forcing's quadratic hold are solved exactly per step (:func:`.translation.exact_propagator`,
:func:`.translation.hold_drive`, vectorised over all steps); ``n`` is held as the polynomial
through its last ``ETD_ORDER`` values, whose exact response is also in the propagator: one
evaluation of ``n`` per step (RK4 needs four).  The first ``ETD_ORDER - 1`` steps, and those after
a re-wrap of the matrix kind (which changes the chart of ``gamma``), are RK4 steps that build the
history.  Multistep extrapolation needs ``h * lambda_max`` small (``ETD_STEP``, as RK4's
``RK4_STEP``): the default substeps follow it, and grow (at least doubling, from the error's
``h^5`` law) while the pass's error estimate (:func:`_etd_rollout`) exceeds ``ETD_TOL``: fast
turns far from the goal (large ``|gamma| |omega|``) and demonstrations with much detail per
``tau`` need that, the thesis's 1-s demonstrations at 500 samples do not.  A refined pass needs
the forcing on its finer grid: it is evaluated on every ``k``-th fine time only, as the bases'
width allows, and interpolated in between (:func:`sparse_forcing`).

``J_r^{-1}`` is singular at ``|gamma| = 2 pi`` (a full turn, reachable by the quaternion kind's
error).  Both plain-float loops stop there (or on NaN) instead of evaluating ``tan`` beyond it: an
"etd" pass whose extrapolation blew up near a full turn counts as an infinite error estimate and
is refined (``INF_GROW``); with ``substeps`` given, after the last pass, or in "rk4", the rollout
raises a :class:`ParameterError` naming ``goal_orientation`` that recommends ``log_quaternion``.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..errors import ParameterError, field_error
from . import dynamics, rotations, so3
from .basis import time_width
from .phase import phase
from .translation import (
    DEFAULT_INTEGRATION,
    Integration,
    _grid,
    _linear_coefficients,
    exact_propagator,
    fine_times,
    hold_drive,
    lfilter,
    refine_uniform,
    translation_rollout,
)

ORIENTATION_METHODS = ("etd", "rk4", "thesis", "rk")
RK4_STEP = 0.25  # default RK4 substeps keep h * (fastest rate of the linear part) below this
ETD_STEP = 0.25  # the same bound for "etd" (its error is that of extrapolating n over a step)
ETD_ORDER = 5  # n is extrapolated through its last 5 values (the loop below is written for 5)
ETD_TOL = 1e-6  # rad: without substeps given, "etd" refines until its estimate is below
ETD_REFINE = 4  # passes at most
ETD_MAX_STEPS = 2_000_000  # steps of one pass at most (the refinement stops there)
FORCING_SPACING = 10.0  # a pass evaluates F every (narrowest basis deviation in time) / this at least
INF_GROW = 4.0  # substeps x this after a pass whose extrapolation reached a full turn (first pass: RK4's)
FULL_TURN2 = 4.0 * math.pi**2  # |gamma|^2 at a full turn: J_r^{-1} (its cot(|gamma| / 2)) is singular there


class _FullTurn(Exception):
    """Raised by the plain-float loops when ``|gamma|`` reaches ``2 pi`` (or the state is NaN)."""


def _rk4_substeps(dt: float, kk: float, dd: float, limit: float = RK4_STEP) -> int:
    """Substeps so that ``h * lambda_max <= limit`` (RK4 is stable below 2.78, accurate well below)."""
    disc = dd * dd - 4.0 * kk
    rate = 0.5 * (dd + math.sqrt(disc)) if disc >= 0 else math.sqrt(kk)
    return max(1, math.ceil(dt * rate / limit))


def etd_substeps(t, tau, gains) -> int:
    """The default substeps of "etd" on times ``t`` (``h * lambda_max <= ETD_STEP``)."""
    kk, dd, _ = _linear_coefficients(tau, gains)
    return _rk4_substeps(t[1] - t[0], kk, dd, ETD_STEP)


def orientation_rollout(o, t, tau, state, integration: Integration = DEFAULT_INTEGRATION):
    """``(R (T,3,3), omega (T,3))`` of a matrix or quaternion :class:`.primitives.OrientationDmp`.

    ``state`` is ``(R_0, R_g, omega_0)``; ``integration.method`` one of :data:`ORIENTATION_METHODS`
    (default "etd"), run by the function :data:`INTEGRATORS` holds for it.  Without substeps
    given, "etd" takes more substeps while its error estimate exceeds ``ETD_TOL``.  The other
    kinds have their own rollouts (:data:`.rollout.ORIENTATION_ROLLOUTS`): a
    :class:`ParameterError` naming ``orientation.kind`` here.
    """
    if o.kind not in ("matrix", "quaternion"):
        raise field_error(ParameterError, "orientation.kind", o.kind,
                          "orientation_rollout integrates the 'matrix' and 'quaternion' kinds only: roll a "
                          "'log_quaternion' model out with orientation_log.log_quaternion_rollout, an 'axes' "
                          "one with axes_rollout, or any model with rollout()")
    method = integration.method or "etd"
    if method not in INTEGRATORS:
        raise field_error(ParameterError, "method", method, f"orientation methods are {ORIENTATION_METHODS}")
    r0, rg, _ = state
    terms = []  # (S, b), when first needed (not at all for "etd" given fine_forcing and no refinement)

    def force(times):
        if not terms:
            terms.extend(o.scaling_terms(r0, rg))
        return dynamics.forcing(phase(times, tau, o.gains.alpha_x), o.weights, o.basis.centers,
                                o.basis.widths, *terms)

    return INTEGRATORS[method](o, t, tau, state, integration, force)


def _etd(o, t, tau, state, integration, force):
    """"etd": passes of :func:`_etd_rollout`, refined while the error estimate exceeds ``ETD_TOL``."""
    r0, rg, w0 = state
    substeps, fine_forcing = integration.substeps, integration.fine_forcing
    z0 = tuple((-o.displacement(r0, rg)).tolist()) + tuple(map(float, w0))
    n_sub = substeps or etd_substeps(t, tau, o.gains)
    for _ in range(ETD_REFINE):
        z, estimate = _etd_rollout(o, z0, t, tau, force, n_sub, fine_forcing)
        if substeps is not None or not estimate > ETD_TOL or n_sub * (len(t) - 1) >= ETD_MAX_STEPS:
            break
        # the error goes as h^5 once converging; 1/4 and a 1.2 margin: rough forcing converges slower at first
        # (a pass that reached a full turn, estimate inf, is retried with INF_GROW times the substeps)
        grow = max(2.0, 1.2 * (estimate / ETD_TOL) ** 0.25) if estimate < math.inf else INF_GROW
        n_sub = min(math.ceil(grow * n_sub), max(1, ETD_MAX_STEPS // (len(t) - 1)))
        fine_forcing = None
    if z is None:
        raise _full_turn_error(o, r0, rg, "etd", n_sub)
    from scipy.spatial.transform import Rotation  # on first use (decisions: start-up)

    return Rotation.from_rotvec(z[:, :3]).as_matrix() @ rg, z[:, 3:6]  # R = exp(-[gamma]x) R_g, e = -gamma


def _rk4(o, t, tau, state, integration, force):
    """"rk4": :func:`_rk4_gamma` with substeps keeping ``h * lambda_max <= RK4_STEP``."""
    r0, rg, w0 = state
    kk, dd, uu = _linear_coefficients(tau, o.gains)  # omega' = kk gamma - dd omega + uu F
    n_sub = integration.substeps or _rk4_substeps(t[1] - t[0], kk, dd)
    tf = _grid(t, n_sub)
    u = (uu * force(np.linspace(tf[0], tf[-1], 2 * len(tf) - 1))).tolist()  # steps and midpoints
    try:
        gam = _rk4_gamma(o.displacement(r0, rg).tolist(), list(map(float, w0)), u, tf[1] - tf[0], kk, dd,
                         o.kind == "matrix")[::n_sub]
    except _FullTurn:
        raise _full_turn_error(o, r0, rg, "rk4", n_sub) from None
    from scipy.spatial.transform import Rotation  # on first use (decisions: start-up)

    return Rotation.from_rotvec(-gam[:, :3]).as_matrix() @ rg, gam[:, 3:]


def _thesis(o, t, tau, state, integration, force):
    """"thesis": 2.20/2.21, then the step 2.23 on the matrix (or, quaternion kind, on S^3)."""
    r0, rg, w0 = state
    gains, dt = o.gains, t[1] - t[0]
    dynamics.check_thesis_samples(t[-1] - t[0], len(t), tau, gains.alpha_y_dot, gains.alpha_y)
    f = force(t)
    omega = np.empty((len(t), 3))
    omega[0] = w0
    if o.kind == "matrix":
        r = np.empty((len(t), 3, 3))
        r[0] = r0
        for i in range(1, len(t)):
            acc = dynamics.transformation_acceleration(so3.rotation_error(rg, r[i - 1]), omega[i - 1], f[i - 1],
                                                       tau, gains.alpha_y_dot, gains.alpha_y)
            r[i], omega[i] = dynamics.thesis_step(r[i - 1], omega[i - 1], acc, dt, so3.advance_rotation)
        return r, omega
    q, qg = o.quaternions(r0, rg)
    quats = np.empty((len(t), 4))
    quats[0] = q
    for i in range(1, len(t)):
        acc = dynamics.transformation_acceleration(so3.quat_error(qg, q), omega[i - 1], f[i - 1], tau,
                                                   gains.alpha_y_dot, gains.alpha_y)
        q, omega[i] = dynamics.thesis_step(q, omega[i - 1], acc, dt, so3.advance_quaternion)
        quats[i] = q
    r = rotations.quat_to_matrix(quats)
    r[0] = r0
    return r, omega


def _full_turn_error(o, r0, rg, method, n_sub) -> ParameterError:
    """The typed error of a rollout whose ``|gamma|`` reached ``2 pi`` (``gamma' = -J_r^{-1} omega``
    is singular there: a full turn away from the goal is not a point of the quaternion error's chart)."""
    turn = math.degrees(float(np.linalg.norm(o.displacement(r0, rg))))
    return field_error(ParameterError, "goal_orientation", f"{turn:.2f} deg from start_orientation",
                       f"the {o.kind} DMP's error |gamma| reached a full turn (2 pi) during the {method!r} rollout "
                       f"({n_sub} substeps), where its dynamics gamma' = -J_r(gamma)^-1 omega are singular: use "
                       f"orientation='log_quaternion' (linear in the log error), or a start/goal pair less "
                       f"than a full turn apart")


def sparse_forcing(force, tf: np.ndarray, sigma: float) -> np.ndarray:
    """``force`` on the :func:`.translation.fine_times` of ``tf``, evaluated on every ``k``-th of them.

    ``k`` is the largest divisor of the fine intervals with ``k`` fine spacings at most
    ``sigma / FORCING_SPACING`` (``sigma``: the narrowest basis function's deviation in time);
    the others come from :func:`.translation.refine_uniform` (degree 5, error ~ ``(k h / sigma)^6``,
    negligible at ``FORCING_SPACING``, see docs/decisions.md).  With bases
    narrower than ``FORCING_SPACING`` fine spacings ``k = 1``: every fine time is evaluated.
    """
    fine = fine_times(tf)
    intervals = len(fine) - 1
    k = min(int(sigma / (FORCING_SPACING * (fine[1] - fine[0]))), intervals, 256)
    while k > 1 and intervals % k:
        k -= 1
    if k <= 1:
        return force(fine)
    return refine_uniform(force(fine[::k]), k)


def _etd_rollout(o, z0, t, tau, force, n_sub, fine_forcing):
    """One "etd" pass with ``n_sub`` substeps: the samples' ``(e, omega, n)`` rows and the error estimate.

    The estimate is Adams-Bashforth's local error ``gamma_5 h |nabla^5 n|`` (``gamma_5 = 95/288``,
    Hairer, Norsett & Wanner, *Solving ODEs I*, III.1; the fifth backward difference of the ``n``
    the pass computed, none across a re-wrap), accumulated as the step map carries it: decaying
    at the slowest rate of ``Phi``; its maximum over the motion.  It tracks the true error on the
    thesis demos and is low where a turn beyond 250 deg amplifies errors (docs/decisions.md); a
    refined pass also takes the forcing on its finer grid (:func:`sparse_forcing`).
    """
    gains, wrap = o.gains, o.kind == "matrix"
    kk, dd, uu = _linear_coefficients(tau, gains)
    tf = _grid(t, n_sub)
    step = tf[1] - tf[0]
    if fine_forcing is None:
        f = sparse_forcing(force, tf, tau * time_width(o.basis.centers, o.basis.widths, gains.alpha_x))
    else:
        f = fine_forcing
    prop, etd_gains = _etd_setup(kk, dd, step)
    drive = hold_drive(prop, uu * f, step)
    drive = drive.reshape(len(drive), -1).tolist()  # rows (e0..e2, w0..w2)
    rk_sub = _rk4_substeps(step, kk, dd)
    stages = np.arange(2 * rk_sub + 1) * (step / (2 * rk_sub))

    ahead = {}  # k -> (state at tf[k], state at tf[k + 1]) of RK4 steps already taken

    def rk4_step(k, state):  # one step from tf[k]; the forcing at RK4's stages (substeps)
        hit = ahead.pop(k, None)
        if hit is not None and hit[0] == state:
            return hit[1]
        if rk_sub == 1:  # the history's steps in one call (the loop asks for them in a row)
            count = min(ETD_ORDER - 1, len(drive) - k)
            g = _rk4_gamma([-v for v in state[:3]], state[3:], (uu * f[2 * k:2 * (k + count) + 1]).tolist(),
                           step, kk, dd, False)[1:].tolist()
        else:
            g = _rk4_gamma([-v for v in state[:3]], state[3:], (uu * force(tf[k] + stages)).tolist(),
                           step / rk_sub, kk, dd, False)[-1:].tolist()
        rows = [state] + [(-r[0], -r[1], -r[2], r[3], r[4], r[5]) for r in g]
        for j in range(1, len(rows) - 1):
            ahead[k + j] = (rows[j], rows[j + 1])
        return rows[1]

    try:
        z, wraps = _etd_gamma(z0, drive, etd_gains, rk4_step, wrap)
    except _FullTurn:  # the multistep extrapolation (or the motion itself) reached |gamma| = 2 pi
        return None, math.inf
    local = 95.0 / 288.0 * step * np.linalg.norm(np.diff(z[:-1, 6:], ETD_ORDER, axis=0), axis=1)
    for k in wraps:  # windows j .. j + 5 that hold the chart change between steps k and k + 1
        local[max(0, k - ETD_ORDER + 1):k + 1] = 0.0
    disc = dd * dd - 4.0 * kk
    slow = 0.5 * (dd - math.sqrt(disc)) if disc >= 0 else 0.5 * dd  # the slowest decay rate of Phi
    carried = lfilter([1.0], [1.0, -math.exp(-slow * step)], local)  # errors fade as the system's
    return z[::n_sub], float(carried.max()) if len(carried) else 0.0


@functools.lru_cache(maxsize=64)
def _etd_setup(kk: float, dd: float, step: float) -> tuple[np.ndarray, tuple[float, ...]]:
    """The propagator of a step and its :func:`_etd_gains` (cached: a model's rollouts repeat them)."""
    prop = exact_propagator(kk, dd, step, nonlinear=ETD_ORDER)
    return prop, _etd_gains(prop, step)


def _etd_gains(prop: np.ndarray, h: float) -> tuple[float, ...]:
    """``Phi`` (4 floats) and the gains ``A_j`` (e row, then omega row) of ``n_{k-j}``, j < ETD_ORDER.

    ``n(s) = sum_j n_{k-j} L_j(s)`` with the Lagrange polynomials on the nodes ``s = -j h``; the
    propagator's columns 5.. are the responses to the input's derivatives ``n^(m)(0)``, and
    ``n^(m)(0) = m! c_jm / h^m`` for ``L_j(s) = sum_m c_jm (s / h)^m``.
    """
    p = ETD_ORDER
    coef = np.linalg.inv(np.vander(-np.arange(p, dtype=float), p, increasing=True))  # c[m, j]
    scale = np.array([math.factorial(m) / h**m for m in range(p)])
    gains = prop[:2, 5:5 + p] @ (scale[:, None] * coef)
    return tuple(float(v) for v in prop[:2, :2].ravel()) + tuple(float(v) for v in gains.ravel())


def _etd_gamma(state, drive, gains, rk4_step, wrap):
    """The "etd" steps (module doc) on ``(e, omega) = (-gamma, omega)`` in plain floats.

    ``drive`` holds the forcing's per-step responses (``M`` rows ``(e, omega)``), ``gains`` come
    from :func:`_etd_gains`: ``z_{k+1} = Phi z_k + drive_k + sum_j A_j n_{k-j}``.
    ``rk4_step(k, state)`` is one RK4 step from step ``k``: it fills the history of ``n`` at the
    start and after a re-wrap (the matrix kind: ``gamma`` jumps to the antipode, the same rotation
    in another chart, where the old history of ``n`` does not apply).  Written out in scalars
    (and ``n`` inline): a numpy call or a function call per step costs more than the arithmetic.
    """
    sqrt, tan, pi2, full2 = math.sqrt, math.tan, math.pi**2, FULL_TURN2
    p00, p01, p10, p11, a0, a1, a2, a3, a4, b0, b1, b2, b3, b4 = gains
    e0, e1, e2, w0, w1, w2 = state
    i0 = i1 = i2 = j0 = j1 = j2 = l0 = l1 = l2 = m0 = m1 = m2 = 0.0  # n_{k-4} .. n_{k-1}
    filled, full = 0, ETD_ORDER - 1  # how many of them belong to the current chart; all
    wraps = []
    out = []
    out += state
    for k, (f0, f1, f2, g0, g1, g2) in enumerate(drive):
        # n = J_r^{-1} omega - omega at e = -gamma, c = (1 - (th/2) cot(th/2)) / th^2 (series near 0)
        th2 = e0 * e0 + e1 * e1 + e2 * e2
        if th2 < 1e-6:
            c = 1.0 / 12.0 + th2 / 720.0
        elif th2 < full2:
            half = 0.5 * sqrt(th2)
            c = (1.0 - half / tan(half)) / th2
        else:  # a full turn, or NaN / inf from an extrapolation that blew up: not a point of the chart
            raise _FullTurn(k)
        x0, x1, x2 = e1 * w2 - e2 * w1, e2 * w0 - e0 * w2, e0 * w1 - e1 * w0
        n0 = c * (e1 * x2 - e2 * x1) - 0.5 * x0
        n1 = c * (e2 * x0 - e0 * x2) - 0.5 * x1
        n2 = c * (e0 * x1 - e1 * x0) - 0.5 * x2
        if filled == full:
            ne0 = p00 * e0 + p01 * w0 + f0 + a0 * n0 + a1 * m0 + a2 * l0 + a3 * j0 + a4 * i0
            ne1 = p00 * e1 + p01 * w1 + f1 + a0 * n1 + a1 * m1 + a2 * l1 + a3 * j1 + a4 * i1
            ne2 = p00 * e2 + p01 * w2 + f2 + a0 * n2 + a1 * m2 + a2 * l2 + a3 * j2 + a4 * i2
            w0 = p10 * e0 + p11 * w0 + g0 + b0 * n0 + b1 * m0 + b2 * l0 + b3 * j0 + b4 * i0
            w1 = p10 * e1 + p11 * w1 + g1 + b0 * n1 + b1 * m1 + b2 * l1 + b3 * j1 + b4 * i1
            w2 = p10 * e2 + p11 * w2 + g2 + b0 * n2 + b1 * m2 + b2 * l2 + b3 * j2 + b4 * i2
            e0, e1, e2 = ne0, ne1, ne2
        else:
            e0, e1, e2, w0, w1, w2 = rk4_step(k, (e0, e1, e2, w0, w1, w2))
            filled += 1
        i0, i1, i2, j0, j1, j2, l0, l1, l2, m0, m1, m2 = j0, j1, j2, l0, l1, l2, m0, m1, m2, n0, n1, n2
        if wrap:
            th2 = e0 * e0 + e1 * e1 + e2 * e2
            if th2 > pi2:  # the matrix log jumps to the antipode: same rotation, angle th - 2 pi
                s = 1.0 - 2.0 * math.pi / sqrt(th2)
                e0, e1, e2 = e0 * s, e1 * s, e2 * s
                filled = 0
                wraps.append(k)
        out += (n0, n1, n2, e0, e1, e2, w0, w1, w2)
    if not e0 * e0 + e1 * e1 + e2 * e2 < full2 or not abs(w0) + abs(w1) + abs(w2) < math.inf:
        raise _FullTurn(len(drive))
    out += (math.nan, math.nan, math.nan)
    return np.fromiter(out, float, len(out)).reshape(-1, 9), wraps  # rows (e, omega, n), the last n NaN


def _rk4_gamma(gamma, omega, u, h, kk, dd, wrap):
    """Fixed-step RK4 on ``(gamma, omega)`` in plain floats (see the module doc).

    ``u`` holds the forcing's acceleration at every step and midpoint (``2 n + 1`` rows).  Per
    stage: ``gamma' = -(w + gamma x w / 2 + c(|gamma|) gamma x (gamma x w))`` with
    ``c = (1 - (th/2) cot(th/2)) / th^2`` (series near 0, finite up to 2 pi) and
    ``omega' = kk gamma - dd omega + u``: the transformation acceleration in its affine form, with
    ``(kk, dd, uu)`` from :func:`.dynamics.affine_coefficients` (probed from the one formula; a
    test checks the two agree).  Written out in scalars: a numpy call on a 3-vector costs more
    than the arithmetic.
    """
    sqrt, cos, sin, pi, full2 = math.sqrt, math.cos, math.sin, math.pi, FULL_TURN2

    def rhs(g0, g1, g2, w0, w1, w2, f):
        th2 = g0 * g0 + g1 * g1 + g2 * g2
        if th2 < 1e-6:
            c = 1.0 / 12.0 + th2 / 720.0
        elif th2 < full2:
            half = 0.5 * sqrt(th2)
            c = (1.0 - half * cos(half) / sin(half)) / th2
        else:  # a full turn (J_r^{-1} singular) or NaN: raised to the caller (see _FullTurn)
            raise _FullTurn()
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
    if not s0 * s0 + s1 * s1 + s2 * s2 < full2 or not abs(s3) + abs(s4) + abs(s5) < math.inf:
        raise _FullTurn()
    return np.array(out, dtype=float)


def _rk(o, t, tau, state, integration, force):
    """"rk": ``solve_ivp`` (DOP853) on ``(R, omega)`` or ``(q, omega)``, an independent reference."""
    r0, rg, w0 = state
    gains = o.gains
    quat = o.kind == "quaternion"
    q0, qg = o.quaternions(r0, rg)

    def rhs(time, s):
        f = force(np.array([time]))[0]
        w = s[-3:]
        if quat:
            q = s[:4] / np.linalg.norm(s[:4])
            err = so3.quat_error(qg, q)
            head = so3.quat_rate(q, w)
        else:
            r = s[:9].reshape(3, 3)
            err = so3.rotation_error(rg, r)
            head = np.cross(w, r.T).T.reshape(-1)  # [omega]x R, column by column
        acc = dynamics.transformation_acceleration(err, w, f, tau, gains.alpha_y_dot, gains.alpha_y)
        return np.concatenate([head, acc])

    from scipy.integrate import solve_ivp  # on first use (decisions: start-up)

    s0 = np.concatenate([q0 if quat else r0.reshape(-1), w0])
    sol = solve_ivp(rhs, (t[0], t[-1]), s0, method="DOP853", t_eval=t, rtol=1e-11, atol=1e-12)
    if quat:
        r = rotations.quat_to_matrix(sol.y[:4].T)
    else:
        u, _, vt = np.linalg.svd(sol.y[:9].T.reshape(-1, 3, 3))
        r = u @ vt  # nearest rotation (the ODE drifts off SO(3) by ~rtol)
    return r, sol.y[-3:].T


#: The orientation integrators of the matrix and quaternion kinds, by method name.
INTEGRATORS = {"etd": _etd, "rk4": _rk4, "thesis": _thesis, "rk": _rk}


def axes_rollout(o, t, tau, state, integration: Integration = DEFAULT_INTEGRATION):
    """``(R, omega)`` of the ``"axes"`` kind: its three 1-D Euler DMPs with the translation methods."""
    r0, rg, w0 = state
    tmethod = "exact" if integration.method in (None, "etd", "rk4") else integration.method
    e0 = so3.matrix_to_euler_zyx(r0)
    eg = so3.matrix_to_euler_zyx(rg)
    rates0 = euler_rates_from_omega(e0, w0)
    angles, rates = [], []
    for j, axis in enumerate(o.axes):
        a0 = float(rotations.nearest_branch(e0[j], axis.start[0]))
        ag = float(rotations.nearest_branch(eg[j], a0 + axis.goal[0] - axis.start[0]))
        S, b = axis.scaling_terms([a0], [ag])
        y, v, _ = translation_rollout(axis, t, tau, (np.array([a0]), np.array([ag]), np.array([rates0[j]])),
                                      (S, b), Integration(tmethod, integration.substeps))
        angles.append(y[:, 0])
        rates.append(v[:, 0])
    angles, rates = np.stack(angles, -1), np.stack(rates, -1)
    from scipy.spatial.transform import Rotation  # on first use (decisions: start-up)

    return Rotation.from_euler("ZYX", angles).as_matrix(), omega_from_euler_rates(angles, rates)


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
