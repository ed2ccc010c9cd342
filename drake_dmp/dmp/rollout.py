"""Regenerating a motion from a learned model (thesis 2.11-2.13, 2.19-2.23).

Time base: ``tau = duration / H`` and the closed-form phase ``x(t) = exp(-alpha_x t / tau)``
(2.5), so the forcing term is a known function of time, evaluated in one vectorised call.

Methods (``rollout(method=...)``), per part:

* translation (linear in ``z = (y - g, v)``): ``"exact"`` (default; the exact step of the
  linear system with the forcing held piecewise-quadratic, run as an IIR filter),
  ``"thesis"`` (2.12/2.13, semi-implicit Euler), ``"rk"`` (``solve_ivp`` DOP853, a reference);
* matrix and quaternion orientations (:mod:`.orientation`): ``"etd"`` (default; exponential
  time differencing in exponential coordinates ``gamma`` centred on the goal, refined to an
  error estimate below 1e-6 rad), ``"rk4"`` (RK4 on the same coordinates), ``"thesis"``
  (2.20/2.21/2.23), ``"rk"`` (``solve_ivp`` on ``(R, omega)`` or ``(q, omega)``);
* ``"log_quaternion"`` (:mod:`.orientation_log`) and ``"axes"``: linear, so the translation's
  methods ("etd"/"rk4"/default mean "exact").

``None``, ``"exact"`` and ``"etd"`` name the defaults of both parts; ``"rk4"`` keeps "exact" for
the translation; ``"thesis"`` and ``"rk"`` apply to both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import DemonstrationError, ParameterError, field_error
from . import dynamics, rotations
from .coupling import COUPLINGS, SphereCoupling, sphere_arrays
from .orientation import (  # noqa: F401 (API)
    ORIENTATION_METHODS,
    axes_rollout,
    etd_substeps,
    euler_rates_from_omega,
    omega_from_euler_rates,
    orientation_rollout,
)
from .orientation_log import log_quaternion_rollout
from .phase import phase, tau_for
from .trajectory import PoseTrajectory
from .translation import (  # noqa: F401 (API)
    DEFAULT_SUBSTEPS,
    TRANSLATION_METHODS,
    Integration,
    _affine,
    _grid,
    fine_times,
    linear_recursion,
    translation_rollout,
)

METHODS = (None, "exact", "etd", "rk4", "thesis", "rk")  # rollout(method=...): see the module doc
MAX_SAMPLES = 10_000_000  # a rollout holds ~20 floats per sample: 10 M samples are ~2 GB
DEFAULT_COUPLING = "distance"  # rollout(obstacles=..., coupling=None): see docs/decisions
OBSTACLE_STEPS = 1000  # with obstacles, the translation steps at least this often per rollout
MIN_DISTANCE = 1e-4  # the distance term's clamp, in units of the movement's size
MAX_ACCELERATION = 10.0  # its bound, in units of the spring's stiffness times the movement's size


#: A rollout's output: the one pose-trajectory type, with the integrated rates known.
Trajectory = PoseTrajectory


@dataclass(frozen=True)
class Movement:
    """Where and how long a rollout goes; ``None`` keeps the demonstration's value.

    Positions in the model's units, orientations as a 3x3 rotation matrix or a ``(w, x, y, z)``
    quaternion, ``duration`` in seconds, ``samples`` evenly spaced over it.
    """

    start: object = None
    goal: object = None
    start_orientation: object = None
    goal_orientation: object = None
    duration: float | None = None
    samples: int | None = None


@dataclass(frozen=True)
class RolloutOptions:
    """Start velocities (default: at rest; angular velocity in the world frame), substeps, and
    spherical obstacles to avoid.

    ``obstacles``: :class:`.coupling.Sphere` or ``(x, y, z, r)`` values in the model's units (a
    3-D translation part); ``coupling``: the term, one of :data:`.coupling.COUPLINGS` (default
    ``"distance"``); ``coupling_gains``: keyword arguments of the term's function.
    """

    start_velocity: object = None
    start_angular_velocity: object = None
    substeps: int | None = None
    obstacles: tuple = ()
    coupling: str | None = None
    coupling_gains: dict | None = None


def rollout(model, movement: Movement | None = None, method=None, options: RolloutOptions | None = None):
    """Roll ``model`` out (see :meth:`.model.DmpModel.rollout`); returns a :class:`Trajectory`.

    ``method`` is one of :data:`METHODS`: ``None``, ``"exact"`` and ``"etd"`` name the default of
    both parts ("exact" translation, "etd" orientation); ``"rk4"`` keeps "exact" for the
    translation and integrates the orientation with RK4; ``"thesis"`` and ``"rk"`` apply to both.
    """
    movement, options = movement or Movement(), options or RolloutOptions()
    if method not in METHODS:
        raise field_error(ParameterError, "method", method, f"must be one of {METHODS[1:]} (or None)")
    duration = model.duration if movement.duration is None else _positive(movement.duration, "duration")
    samples = model.n_samples if movement.samples is None else _count(movement.samples)
    if samples > MAX_SAMPLES:
        raise field_error(ParameterError, "samples", samples, f"must be at most {MAX_SAMPLES}")
    substeps = None if options.substeps is None else _count(options.substeps, "substeps", 1)
    p, o = model.translation, model.orientation
    if p is not None:
        y0, g, v0 = _translation_state(p, movement, options)
        S, b = p.scaling_terms(y0, g)
    elif movement.start is not None or movement.goal is not None:
        name = "goal" if movement.goal is not None else "start"
        raise field_error(ParameterError, name, getattr(movement, name), "the model has no translation part")
    if o is not None:
        r0, rg, w0 = _orientation_state(o, movement, options)
    elif movement.start_orientation is not None or movement.goal_orientation is not None:
        name = "goal_orientation" if movement.goal_orientation is not None else "start_orientation"
        raise field_error(ParameterError, name, "given", "the model has no orientation part")
    tmethod = "exact" if method in (None, "exact", "etd", "rk4") else method
    omethod = "etd" if method in (None, "exact", "etd") else method
    t = np.linspace(0.0, duration, samples)
    tau = tau_for(duration, model.phase_horizon)
    coupling, tsub = None, substeps
    if options.obstacles is not None and len(options.obstacles):
        coupling = _sphere_coupling(p, options, (y0, g), tau)
        tsub = substeps or -(-OBSTACLE_STEPS // (samples - 1))
    elif options.coupling is not None or options.coupling_gains:
        raise field_error(ParameterError, "coupling", options.coupling, "needs obstacles")
    parts = {}
    fp = fo = None
    if p is not None and o is not None and o.kind != "axes" and omethod == "etd" and _same_basis(p, o):
        n_sub = substeps or etd_substeps(t, tau, o.gains)  # the orientation's first pass
        if n_sub == (tsub or DEFAULT_SUBSTEPS["exact"]):  # the two parts step on one grid
            fp, fo = _pose_forcing(p, o, t, tau, n_sub, (S, b), o.scaling_terms(r0, rg))
    if p is not None:
        parts["positions"], parts["velocities"], parts["accelerations"] = translation_rollout(
            p, t, tau, (y0, g, v0), (S, b), Integration(tmethod, tsub, fp), coupling)
        parts["position_columns"] = tuple(p.columns)
    if o is not None:
        parts["orientations"], parts["angular_velocities"] = ORIENTATION_ROLLOUTS[o.kind](
            o, t, tau, (r0, rg, w0), Integration(omethod, substeps, fo))
    return PoseTrajectory(t, **parts)


#: The rollout of each orientation kind; each takes the orientation methods (module doc).
ORIENTATION_ROLLOUTS = {"matrix": orientation_rollout, "quaternion": orientation_rollout,
                        "log_quaternion": log_quaternion_rollout, "axes": axes_rollout}


def _sphere_coupling(p, options, state, tau) -> SphereCoupling:
    """The :class:`.coupling.SphereCoupling` of ``options``, checked; the distance term's length
    and acceleration bounds scaled to the movement (the model's units need not be metres)."""
    if p is None or p.dim != 3:
        raise field_error(ParameterError, "obstacles", "given", "need a 3-D translation part")
    try:
        centers, radii = sphere_arrays(options.obstacles)
    except (TypeError, IndexError, ValueError) as exc:
        raise field_error(ParameterError, "obstacles", list(options.obstacles)[:3], str(exc)) from None
    term = options.coupling or DEFAULT_COUPLING
    if term not in COUPLINGS:
        raise field_error(ParameterError, "coupling", term, f"must be one of {COUPLINGS}")
    gains = dict(options.coupling_gains or {})
    if term == "distance":
        y0, g = state
        size = max(float(np.linalg.norm(g - y0)), float(radii.max()))
        k, _, _ = _affine(float(tau), float(p.gains.alpha_y_dot), float(p.gains.alpha_y))
        gains.setdefault("min_distance", MIN_DISTANCE * size)
        gains.setdefault("max_acceleration", MAX_ACCELERATION * k * size)
    return SphereCoupling(centers, radii, term, gains)


def _translation_state(p, movement, options):
    """``(y0, g, v0)`` of a movement, checked."""
    y0 = p.start if movement.start is None else _vector(movement.start, p.dim, "start")
    g = p.goal if movement.goal is None else _vector(movement.goal, p.dim, "goal")
    v = options.start_velocity
    return y0, g, np.zeros(p.dim) if v is None else _vector(v, p.dim, "start_velocity")


def _orientation_state(o, movement, options):
    """``(R_0, R_g, omega_0)`` of a movement, checked."""
    r0 = o.start if movement.start_orientation is None else as_rotation(movement.start_orientation, "start_orientation")
    rg = o.goal if movement.goal_orientation is None else as_rotation(movement.goal_orientation, "goal_orientation")
    w = options.start_angular_velocity
    return r0, rg, np.zeros(3) if w is None else _vector(w, 3, "start_angular_velocity")


def _same_basis(p, o) -> bool:
    return (p.gains.alpha_x == o.gains.alpha_x and np.array_equal(p.basis.centers, o.basis.centers)
            and np.array_equal(p.basis.widths, o.basis.widths))


def _pose_forcing(p, o, t, tau, substeps, terms_p, terms_o):
    """Both parts' forcing on the fine grid in one :func:`.dynamics.forcing` call (shared basis).

    The weights side by side and a block-diagonal scaling: the activations, most of the cost of a
    forcing evaluation, are computed once.  Returns ``(F_translation, F_orientation)``.
    """
    (sp, bp), (so, bo) = terms_p, terms_o
    d = p.dim
    scale = np.zeros((d + 3, d + 3))
    scale[:d, :d], scale[d:, d:] = sp, so
    x = phase(fine_times(_grid(t, substeps)), tau, p.gains.alpha_x)
    f = dynamics.forcing(x, np.concatenate([p.weights, o.weights], axis=1), p.basis.centers,
                         p.basis.widths, scale, np.concatenate([bp, bo]))
    return f[:, :d], f[:, d:]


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
            return rotations.quat_to_matrix(rotations.check_quaternions(arr, name))
        if arr.shape == (3, 3):
            return rotations.check_rotations(arr, name)
    except DemonstrationError as exc:  # the shared checks raise DemonstrationError: re-type it
        raise ParameterError(str(exc)) from None
    raise field_error(ParameterError, name, arr.shape, "must be a 3x3 rotation matrix or a (w,x,y,z) quaternion")
