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

from ..errors import DemonstrationError, ParameterError, field_error
from . import so3
from .orientation import (  # noqa: F401 (API)
    ORIENTATION_METHODS,
    axes_rollout,
    euler_rates_from_omega,
    omega_from_euler_rates,
    orientation_rollout,
)
from .phase import tau_for
from .translation import TRANSLATION_METHODS, linear_recursion, translation_rollout  # noqa: F401 (API)

MAX_SAMPLES = 10_000_000  # a rollout holds ~20 floats per sample: 10 M samples are ~2 GB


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
    if samples > MAX_SAMPLES:
        raise field_error(ParameterError, "samples", samples, f"must be at most {MAX_SAMPLES}")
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
            out.orientations, out.angular_velocities = axes_rollout(o, t, tau, r0, rg, w0, omethod, substeps)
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
