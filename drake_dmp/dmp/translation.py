"""Translational rollout integrators (thesis 2.12/2.13); see :mod:`.rollout` for the methods.

The transformation system is linear and time-invariant in ``z = (y - g, v)`` per dimension, with
a forcing that is a known function of time, so the "exact" and "thesis" updates are both linear
recursions ``z_{k+1} = Phi z_k + drive_k`` run by :func:`linear_recursion`.

The "exact" step is the exponential (ETD) step of :func:`exact_propagator`: the orientation's
"etd" integrator (:mod:`.orientation`) uses the same propagator and forcing drive, plus its
nonlinear term.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, field_error
from . import dynamics
from .phase import phase

TRANSLATION_METHODS = ("exact", "thesis", "rk")
DEFAULT_SUBSTEPS = {"exact": 1}
PREDICTION_WINDOW = 32  # steps of free motion predicted after leaving an obstacle's influence


@dataclass(frozen=True)
class Integration:
    """How one part of a rollout is integrated.

    ``method``: ``None`` for the part's default; ``substeps``: ``None`` for the method's default;
    ``fine_forcing``: the forcing already evaluated on the :func:`fine_times` of the substep grid
    (the pose rollout evaluates both parts' forcing in one call), or ``None``.
    """

    method: str | None = None
    substeps: int | None = None
    fine_forcing: np.ndarray | None = None


DEFAULT_INTEGRATION = Integration()  # each part's default method and substeps


def _grid(t: np.ndarray, substeps: int) -> np.ndarray:
    m = (len(t) - 1) * substeps
    return np.linspace(t[0], t[-1], m + 1)


def _linear_coefficients(tau, gains) -> tuple[float, float, float]:
    """``a = -k (y - g) - d v + u F``: :func:`.dynamics.affine_coefficients` of these gains."""
    return _affine(float(tau), float(gains.alpha_y_dot), float(gains.alpha_y))


_affine = functools.lru_cache(maxsize=64)(dynamics.affine_coefficients)  # pure: probed once per gains


def thesis_map(p, tau: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``(phi, gain)`` of :class:`.primitives.TranslationDmp` ``p``'s thesis step of ``dt``:
    ``z_{k+1} = phi z_k + gain (u_k + c_k)`` per axis, ``z = (y - g, v)``, ``u_k`` the forcing's
    acceleration at ``t_k`` (:func:`forcing_drive`), ``c_k`` a coupling acceleration."""
    kk, dd, _ = _linear_coefficients(tau, p.gains)
    return _thesis_map(kk, dd, dt)


def forcing_at(p, t, tau: float, terms) -> np.ndarray:
    """The forcing ``F`` ``(T, D)`` of ``p`` at times ``t`` (the phase's closed form 2.5), with the
    scaling ``terms = (S, b)``."""
    return dynamics.forcing(phase(np.asarray(t, dtype=float), tau, p.gains.alpha_x), p.weights, p.basis.centers,
                            p.basis.widths, *terms)


def forcing_drive(p, t, tau: float, terms) -> np.ndarray:
    """``u F(t)`` ``(T, D)``: the forcing's acceleration in ``dv/dt`` at times ``t`` (:func:`forcing_at`)."""
    return _linear_coefficients(tau, p.gains)[2] * forcing_at(p, t, tau, terms)


def _thesis_map(kk: float, dd: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`.dynamics.thesis_step` (2.12/2.13) as ``z_{k+1} = phi z_k + gain u_k`` on ``z = (y - g, v)``.

    The step is linear in ``(y, v, a)`` and ``a = -kk (y - g) - dd v + u``: probing it with unit
    inputs gives ``phi`` and ``gain`` without writing the update a second time.
    """
    (yy, vy), (yv, vv), (ya, va) = (dynamics.thesis_step(*unit, dt)
                                    for unit in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))
    phi = np.array([[yy - kk * ya, yv - dd * ya], [vy - kk * va, vv - dd * va]])
    return phi, np.array([ya, va])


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


def fine_times(tf: np.ndarray) -> np.ndarray:
    """The (sub)steps of ``tf`` and their midpoints: where the rollouts evaluate the forcing."""
    return np.linspace(tf[0], tf[-1], 2 * len(tf) - 1)


def refine_uniform(values: np.ndarray, stride: int, order: int = 6) -> np.ndarray:
    """Samples on a uniform grid ``stride`` times finer, ``(M + 1, D) -> (stride M + 1, D)``.

    Piecewise Lagrange interpolation of degree ``order - 1`` through the ``order`` nodes
    around each interval (one-sided at the ends); the nodes are kept exactly.  For a smooth
    forcing (Gaussian bases of width ``sigma`` in time) the error goes as ``(spacing / sigma)^order``.
    """
    m = len(values) - 1
    if stride == 1:
        return values
    p = min(order, m + 1)
    first = np.clip(np.arange(m) - (p // 2 - 1), 0, m + 1 - p)  # stencil start of each interval
    rel = np.arange(m) - first  # the interval's left node within its stencil
    nodes = np.arange(p, dtype=float)
    at = rel[:, None] + np.arange(stride) / stride  # (M, stride) positions within the stencil
    lag = np.ones(at.shape + (p,))
    for j in range(p):
        for i in range(p):
            if i != j:
                lag[..., j] *= (at - nodes[i]) / (nodes[j] - nodes[i])
    windows = np.lib.stride_tricks.sliding_window_view(values, p, axis=0)[first]  # (M, D, p)
    out = np.empty((stride * m + 1,) + values.shape[1:])
    out[:-1] = np.einsum("msj,mdj->msd", lag, windows).reshape((stride * m,) + values.shape[1:])
    out[-1] = values[-1]
    return out


def exact_propagator(kk: float, dd: float, step: float, nonlinear: int = 0) -> np.ndarray:
    """``expm(A step)`` (read-only, cached: rollouts of one model repeat the same few steps);
    see :func:`_propagator`."""
    return _propagator(float(kk), float(dd), float(step), int(nonlinear))


@functools.lru_cache(maxsize=64)
def _propagator(kk: float, dd: float, step: float, nonlinear: int) -> np.ndarray:
    """``expm(A step)`` of the transformation system augmented with its inputs' holds.

    State ``(e, v, u, du, ddu)`` with ``e' = v``, ``v' = -kk e - dd v + u`` (``e = y - g``) and
    ``u`` a quadratic in time (``ddu' = 0``): the upper-left 2x2 block is the step map ``Phi``,
    the next three columns the response to ``(u, du, ddu)`` at the step's start.  With
    ``nonlinear = p > 0`` a second input ``n``, a polynomial of degree ``p - 1`` in time, drives
    ``e' = v + n``: columns ``5 .. 4 + p`` are the responses to ``n, dn, ..., n^(p-1)`` at the
    step's start (the orientation's exponential integrator).
    """
    size = 5 + nonlinear
    aug = np.zeros((size, size))
    aug[:2, :2] = [[0.0, 1.0], [-kk, -dd]]
    aug[1, 2] = aug[2, 3] = aug[3, 4] = 1.0
    if nonlinear:
        aug[0, 5] = 1.0
        for i in range(5, size - 1):
            aug[i, i + 1] = 1.0
    out = _expm(aug * step)
    out.setflags(write=False)
    return out


def hold_drive(prop: np.ndarray, u: np.ndarray, step: float) -> np.ndarray:
    """Per-step response ``(M, 2, D)`` to the forcing's acceleration ``u`` given on the
    :func:`fine_times` (``2 M + 1`` rows): ``u`` is held piecewise-quadratic through its values
    at each step's ends and midpoint, ``u(s) = u0 + b1 s + b2 s^2``, and ``prop`` is
    :func:`exact_propagator` of the step."""
    u0, um, u1 = u[:-2:2], u[1::2], u[2::2]
    b1 = 4.0 * um - 3.0 * u0 - u1  # b1 step
    b2 = 4.0 * (u0 - 2.0 * um + u1)  # 2 b2 step^2
    gu = prop[:2, 2:5]
    out = np.empty((len(u0), 2) + u.shape[1:])
    for s in range(2):  # the responses to u0, du = b1, ddu = 2 b2
        row = out[:, s]
        np.multiply(u0, gu[s, 0], out=row)
        row += b1 * (gu[s, 1] / step)
        row += b2 * (gu[s, 2] / step**2)
    return out


def lfilter(b, a, x, axis: int = -1):
    """:func:`scipy.signal.lfilter`, imported on first use: scipy.signal takes ~0.5 s to import,
    which the Drake systems and most cli commands never need."""
    from scipy.signal import lfilter as scipy_lfilter

    return scipy_lfilter(b, a, x, axis=axis)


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


def coupled_recursion(phi: np.ndarray, gain: np.ndarray, z0: np.ndarray, drive: np.ndarray, goal: np.ndarray,
                      coupling, step: float) -> np.ndarray:
    """:func:`linear_recursion` plus a coupling acceleration held over each step of length ``step``,
    ``z_{k+1} = phi z_k + drive_k + gain c(y_k, v~_{k+1})`` (``gain (2,)``: the step's response to
    a unit acceleration; ``v~_{k+1}``: the velocity the step reaches without the coupling, so that
    the coupling acts on the approach the step would make), ``coupling`` a
    :class:`.coupling.SphereCoupling`.

    Where the coupling is zero (``coupling.near`` false) the recursion is linear: the free motion
    is predicted by :func:`linear_recursion` and only the steps where it acts are taken one by
    one (``coupling.acceleration`` is exactly zero where ``near`` is false).  Returns ``(M + 1, 2, D)``.
    """
    m = drive.shape[0]
    z = np.empty((m + 1,) + drive.shape[1:])
    z[0] = z0
    j, window = 0, m
    while j < m:
        stop = min(m, j + window)
        free = linear_recursion(phi, z[j], drive[j:stop])
        hits = np.flatnonzero(coupling.near(free[:, 0] + goal, free[:, 1]))
        if hits.size == 0:
            z[j:stop + 1] = free
            j, window = stop, 2 * window
            continue
        first = int(hits[0])
        z[j:j + first + 1] = free[:first + 1]
        j += first
        stepped = False
        while j < m:
            ahead = phi @ z[j] + drive[j]  # the step without the coupling: its velocity is the one to act on
            c = coupling.acceleration(z[j, 0] + goal, ahead[1], step)
            if stepped and not c.any():  # left the obstacles' reach: linear again
                break
            z[j + 1] = ahead + gain[:, None] * c
            j += 1
            stepped = True
        window = PREDICTION_WINDOW  # it may come back soon: predict a short stretch first
    return z


def translation_rollout(p, t, tau, state, terms, integration: Integration = DEFAULT_INTEGRATION, coupling=None):
    """``(y, v, a)`` of a :class:`.primitives.TranslationDmp` on uniform times ``t``.

    ``state`` is ``(y0, g, v0)``, ``terms`` the forcing's scaling ``(S, b)``; ``integration.method``
    one of :data:`TRANSLATION_METHODS` (default "exact"); ``coupling`` (optional) a
    :class:`.coupling.SphereCoupling` whose acceleration is added to ``dv/dt`` (held over each
    (sub)step in "exact" and "thesis", as the Drake systems' coupling input).
    """
    y0, g, v0 = state
    method, substeps, fine_forcing = integration.method or "exact", integration.substeps, integration.fine_forcing
    gains = p.gains

    def force(times):
        return forcing_at(p, times, tau, terms)

    z0 = np.stack([y0 - g, v0])
    kk, dd, uu = _linear_coefficients(tau, gains)
    f_t = None
    if method == "exact":
        n_sub = substeps or DEFAULT_SUBSTEPS["exact"]
        tf = _grid(t, n_sub)
        step = tf[1] - tf[0]
        f = force(fine_times(tf)) if fine_forcing is None else fine_forcing
        f_t = f[::2 * n_sub]  # the samples t are every 2 n_sub-th fine time
        prop = exact_propagator(kk, dd, step)
        if coupling is None:
            z = linear_recursion(prop[:2, :2], z0, hold_drive(prop, uu * f, step))[::n_sub]
        else:
            z = coupled_recursion(prop[:2, :2], prop[:2, 2], z0, hold_drive(prop, uu * f, step), g,
                                  coupling, step)[::n_sub]
        y, v = z[:, 0] + g, z[:, 1]
    elif method == "thesis":
        # 2.12/2.13 (semi-implicit Euler), a linear map of (y - g, v) per step:
        # v_i = v + dt a(y, v, F),  y_i = y + dt v_i
        dt = t[1] - t[0]
        dynamics.check_thesis_samples(t[-1] - t[0], len(t), tau, gains.alpha_y_dot, gains.alpha_y)
        u = forcing_drive(p, t, tau, terms)
        phi, gain = _thesis_map(kk, dd, dt)
        drive = gain[None, :, None] * u[:-1, None, :]
        z = linear_recursion(phi, z0, drive) if coupling is None else coupled_recursion(phi, gain, z0, drive, g,
                                                                                         coupling, dt)
        y, v = z[:, 0] + g, z[:, 1]
    elif method == "rk":
        from scipy.integrate import solve_ivp  # on first use (decisions: start-up)

        dim = p.dim

        def rhs(time, s):
            f = force(np.array([time]))[0]
            acc = dynamics.transformation_acceleration(g - s[:dim], s[dim:], f, tau, gains.alpha_y_dot,
                                                       gains.alpha_y)
            if coupling is not None:
                acc = acc + coupling.acceleration(s[:dim], s[dim:])
            return np.concatenate([s[dim:], acc])

        sol = solve_ivp(rhs, (t[0], t[-1]), np.concatenate([y0, v0]), method="DOP853", t_eval=t,
                        rtol=1e-11, atol=1e-12)
        y, v = sol.y[:dim].T, sol.y[dim:].T
    else:
        raise field_error(ParameterError, "method", method, f"translation methods are {TRANSLATION_METHODS}")
    f_t = force(t) if f_t is None else f_t
    acc = dynamics.transformation_acceleration(g - y, v, f_t, tau, gains.alpha_y_dot, gains.alpha_y)
    if coupling is not None:
        for k in np.flatnonzero(coupling.near(y, v)):
            acc[k] += coupling.acceleration(y[k], v[k])
    return y, v, acc
