"""Learning a DMP from one or several demonstrations (thesis 2.8-2.10, 2.16-2.18, algorithm 1).

A demonstration is any object with ``t (T,)``, ``positions (T, D) | None``,
``position_columns`` and ``orientations (T, 3, 3) | None`` (duck typing: this layer does not
import :mod:`drake_dmp.demonstrations`).  The first demonstration is the *reference*: its
start, goal, duration and sample count become the model's defaults; every demonstration is
learned on its own time base ``tau_i = T_i / H`` with its own start and goal.

Forcing targets come from :func:`.dynamics.forcing_target` (2.8/2.16, the exact inverse of the
acceleration the rollout and the Drake systems use).  The ``thesis`` preset fits the weights
by the thesis's LWR (2.28); the ``default`` preset fits them jointly (``regression="global"``,
:func:`.lwr.global_weights`), which follows the demonstration more closely, noise included
(pass ``smooth=`` or ``regression="lwr"`` for noisy demonstrations).

Rotation: the thesis regresses against ``x gamma(t)`` in 2.18 but rolls out with
``x D``, ``D = diag(log(R_g R_0^T))`` in 2.15/2.19; we use ``D`` in both, as Ude et al. 2014
do, so the weights reproduce the demonstration.  Which orientation kind: ``"matrix"`` (the
thesis) up to about a half turn from the goal; ``"quaternion"`` (Ude) up to about 330 deg;
``"log_quaternion"`` (Koutras & Doulgeri 2020) up to a full turn and the most accurate beyond a
half turn; ``"axes"`` the thesis's per-axis Euler DMPs.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, fields, is_dataclass, replace

import numpy as np

from ..errors import DemonstrationError, ParameterError, field_error
from . import dynamics, rotations, so3
from .basis import time_width
from .derivatives import angular_velocity, time_derivatives
from .lwr import GLOBAL_RIDGE, REGRESSIONS, RIDGE, regress
from .model import ORIENTATION_KINDS, QUATERNION_KINDS, Basis, DmpModel, Gains, OrientationDmp, TranslationDmp
from .phase import phase, tau_for

EULER_COLUMNS = ("alpha", "beta", "gamma")
log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Preset:
    """A named parameterisation.  ``phase_horizon=None`` means ``H = T`` (tau = 1 for the demo)."""

    gains: Gains = field(default_factory=Gains)
    placement: str = "even"
    phase_horizon: float | None = 5.0
    scaling: str = "per_axis"
    n_basis: int = 100
    rotation_basis: int = 100
    overlap: float = 0.7  # "even" placement: basis sigma in time / centre spacing
    unit_tol: float = 1e-3  # |g - y0| below unit_tol * demo size -> unit axis
    regression: str = "lwr"  # "lwr" (thesis 2.28, per basis) or "global" (joint ridge), see .lwr
    ridge: float | None = None  # None: the regression's default (lwr.RIDGE / lwr.GLOBAL_RIDGE)
    doc: str = ""


PRESETS: dict[str, Preset] = {
    "thesis": Preset(
        placement="thesis", phase_horizon=None,
        doc="The thesis verbatim: gains 25/4/1, centres 2.6 and widths 2.7 (DeWolf's pydmps), "
            "x = exp(-t) with t in seconds (H = T), per-axis scaling (g - y0, 2.4/2.15). It keeps the "
            "unit-axis guard: 2.9 verbatim divides by zero on a flat axis (pass unit_tol=0 to "
            "guard exact zeros only)."),
    "default": Preset(
        placement="even", phase_horizon=5.0, regression="global",
        doc="Same gains; H = 5 whatever T is, so the forcing has decayed to 0.7 % at the end of "
            "any demonstration (a 2 s stroke or a 60 s task) and the DMP converges on time; "
            "basis centres even in time with a constant width in time, so the end is resolved "
            "as finely as the middle; per-axis scaling with the unit-axis guard; the weights by "
            "the global ridge regression (module doc, 'Regression'), not LWR."),
}
OVERRIDES = ("alpha_y_dot", "alpha_y", "alpha_x", "phase_horizon", "placement", "overlap", "unit_tol", "ridge",
             "regression")


def _preset(name: str, scaling: str | None, overrides: dict) -> Preset:
    if name not in PRESETS:
        raise field_error(ParameterError, "preset", name, f"must be one of {tuple(PRESETS)}")
    p = PRESETS[name]
    unknown = sorted(set(overrides) - set(OVERRIDES))
    if unknown:
        raise field_error(ParameterError, unknown[0], overrides[unknown[0]], f"unknown option; known: {OVERRIDES}")
    gains = {k: overrides.pop(k) for k in ("alpha_y_dot", "alpha_y", "alpha_x") if k in overrides}
    if overrides.get("ridge", 0.0) is None:
        del overrides["ridge"]
    if "regression" in overrides and overrides["regression"] not in REGRESSIONS:
        raise field_error(ParameterError, "regression", overrides["regression"], f"must be one of {REGRESSIONS}")
    for k, v in list(gains.items()) + [(k, overrides[k]) for k in ("overlap", "unit_tol", "ridge")
                                       if k in overrides]:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v < 0 or (
                v == 0 and k not in ("unit_tol", "ridge")):
            raise field_error(ParameterError, k, v, "must be a positive number")
    if "phase_horizon" in overrides and overrides["phase_horizon"] is not None:
        h = overrides["phase_horizon"]
        if isinstance(h, bool) or not isinstance(h, (int, float)) or not np.isfinite(h) or h <= 0:
            raise field_error(ParameterError, "phase_horizon", h, "must be positive (or None for H = T)")
    if scaling is not None:
        if scaling not in dynamics.SCALINGS:
            raise field_error(ParameterError, "scaling", scaling, f"must be one of {dynamics.SCALINGS}")
        overrides["scaling"] = scaling
    return replace(p, gains=replace(p.gains, **gains), **overrides)


LONG_HORIZON = 20.0  # alpha_x H above this: the phase ends below e^-20 and 2.7's late widths fail


def _warn_long_horizon(preset: str, cfg: Preset, horizon: float) -> None:
    """Warn when ``H = T`` (the thesis preset) makes the phase decay far too much on a long demo.

    With ``x = exp(-alpha_x t / tau)`` and ``tau = T / H`` the phase ends at ``exp(-alpha_x H)``;
    the thesis takes ``H = T`` in seconds, so a 60 s demonstration ends at ``e^-60``: the 2.7 width
    rule then leaves the late basis functions spread over most of the movement, and the forcing
    term (``x`` times the basis mix) vanishes long before the end, so the movement is not imitated.
    """
    if cfg.phase_horizon is None and cfg.gains.alpha_x * horizon > LONG_HORIZON:
        log.warning("preset=%r: alpha_x * T = %.3g, so the phase decays to exp(-%.3g) by the end of "
                    "this %.3g s demonstration (H = T) and the imitation degrades badly; preset='default' "
                    "(H = %g whatever T is) is the robust choice", preset, cfg.gains.alpha_x * horizon,
                    cfg.gains.alpha_x * horizon, horizon, PRESETS["default"].phase_horizon)


def _count(value, name: str, default: int) -> int:
    value = default if value is None else value
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise field_error(ParameterError, name, value, "must be a positive integer")
    return int(value)


def _times(demo, i: int) -> np.ndarray:
    t = np.asarray(getattr(demo, "t", None), dtype=float)
    if t.ndim != 1 or t.size < 3:
        raise field_error(DemonstrationError, f"demos[{i}].t", t.shape, "needs at least 3 samples")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise field_error(DemonstrationError, f"demos[{i}].t", "t", "times must be finite and increase strictly")
    return t


def _array(demo, name: str, i: int, t: np.ndarray, tail: tuple) -> np.ndarray | None:
    value = getattr(demo, name, None)
    if value is None:
        return None
    arr = np.asarray(value, dtype=float)
    if arr.shape[:1] != t.shape or (tail and arr.shape[1:] != tail) or arr.ndim != 1 + max(len(tail), 1):
        raise field_error(DemonstrationError, f"demos[{i}].{name}", arr.shape, f"expected ({t.size}, ...)")
    if not np.all(np.isfinite(arr)):
        raise field_error(DemonstrationError, f"demos[{i}].{name}", "NaN/inf", "must be finite")
    return arr


# ---- one regression ------------------------------------------------------------------------
def _ridge(cfg: Preset) -> float:
    """The ridge the regression uses: the preset's, or the regression's default (written to the model file)."""
    if cfg.ridge is not None:
        return float(cfg.ridge)
    return GLOBAL_RIDGE if cfg.regression == "global" else RIDGE


def _regress(rows, basis: Basis, cfg: Preset) -> np.ndarray:
    x = np.concatenate([r[0] for r in rows])
    f = np.concatenate([r[1] for r in rows])
    s = np.concatenate([np.broadcast_to(r[2], r[1].shape) for r in rows])
    b = np.concatenate([np.broadcast_to(r[3], r[1].shape) for r in rows])
    return regress(cfg.regression, x, f, s, b, basis.centers, basis.widths, _ridge(cfg))


#: Warn when the narrowest basis function's deviation in time is below this fraction of the
#: sample spacing: the regression then only sees the forcing at the samples, and the rollout's
#: forcing steps from one sample's value to the next (docs/decisions.md: the errors per sigma/dt).
NARROW_BASIS = 0.1


def _warn_narrow_basis(basis: Basis, series, horizon: float, alpha_x: float, name: str) -> None:
    """Warn (naming ``name``, the basis count's argument) when the bases are much narrower than the
    demonstrations' sample spacing (``NARROW_BASIS``)."""
    for i, (t, _) in enumerate(series):
        if len(t) < 2:
            continue
        spacing = float(np.max(np.diff(t)))
        sigma = tau_for(t[-1] - t[0], horizon) * time_width(basis.centers, basis.widths, alpha_x)
        if sigma < NARROW_BASIS * spacing:
            fewer = max(1, int(basis.size * sigma / (NARROW_BASIS * spacing)))
            log.warning("%s=%d: the narrowest basis function's deviation in time (%.3g s) is below %.2g of "
                        "demos[%d]'s sample spacing (%.3g s): the regression only sees the forcing at the "
                        "samples and the rollout's forcing steps between them, losing the shape; use at "
                        "most ~%d bases or a denser demonstration", name, basis.size, sigma, NARROW_BASIS, i,
                        spacing, fewer)
            return


def _fit_linear(series, columns, n_basis, cfg: Preset, horizon, size, smooth, name="n_basis") -> TranslationDmp:
    """A :class:`TranslationDmp` from ``series = [(t, y (T, D)), ...]``; ``size`` sets the unit-axis guard."""
    g_ = cfg.gains
    basis = Basis.make(n_basis, g_.alpha_x, horizon, cfg.placement, cfg.overlap)
    _warn_narrow_basis(basis, series, horizon, g_.alpha_x, name)
    y0_ref, g_ref = series[0][1][0], series[0][1][-1]
    unit = np.abs(g_ref - y0_ref) <= cfg.unit_tol * size
    rows = []
    for t, y in series:
        tau = tau_for(t[-1] - t[0], horizon)
        v, a = time_derivatives(t, y, smooth)
        f = dynamics.forcing_target(y[-1] - y, v, a, tau, g_.alpha_y_dot, g_.alpha_y)
        s, b = dynamics.scaling_terms(cfg.scaling, y[0], y[-1], y[0], y[-1], unit, g_.stiffness, learning=True)
        rows.append((phase(t - t[0], tau, g_.alpha_x), f, np.diag(s), b))
    return TranslationDmp(tuple(columns), g_, basis, _regress(rows, basis, cfg), y0_ref.copy(),
                          g_ref.copy(), cfg.scaling, unit)


def _continuous_quaternions(r: np.ndarray) -> np.ndarray:
    """The demonstration's quaternion path, continuous in sign, from ``matrix_to_quat(R_0)``."""
    return rotations.quaternion_path(r)


def _quat_error_series(r: np.ndarray) -> np.ndarray:
    """Ude et al. 2014: ``2 log(q_g * conj(q(t)))`` with ``q_g = q(T)`` on the continuous path.

    The goal is *not* flipped onto the start's hemisphere: Ude's DMP works on S^3, so for a turn
    beyond a half turn the error starts above pi and falls continuously to 0 (a flipped goal
    would make it run away from the goal and jump to 0 at the end).
    """
    q = _continuous_quaternions(r)
    return so3.quat_error(q[-1], q)


HALF_TURN_MARGIN = np.radians(5.0)  # the matrix DMP fails from ~0.5 deg short of a half turn on
#: Ude's "quaternion" kind amplifies errors once |gamma| > pi (.orientation_log): warn beyond this.
UDE_TURN_LIMIT = np.radians(330.0)
#: Both quaternion kinds lose the error's axis at a full turn (q_g * conj(q_0) = -1, D -> 0):
#: a demonstration this close to a full turn from its goal is refused.
FULL_TURN_MARGIN = 1e-6  # rad


def _turn_angles(r: np.ndarray) -> np.ndarray:
    """``|2 log(q_g * conj(q(t)))|`` on the continuous quaternion path, in ``[0, 2 pi]``, computed as
    ``2 atan2(|v|, w)`` so that it stays right at a full turn (where the log's vector is lost)."""
    q = _continuous_quaternions(r)
    p = so3.relative_quaternion(q[-1], q)
    return 2.0 * np.arctan2(np.linalg.norm(p[:, 1:], axis=-1), p[:, 0])


def _check_turns(series, kind: str) -> None:
    """Warnings (and the one refusal) for demonstrations far from their goal, per orientation kind.

    ``"matrix"``: warn within ``HALF_TURN_MARGIN`` of a half turn or beyond (``log(R_g R^T)`` of
    2.14 jumps to the antipode: the learned error is not the demonstrated one and the rollout misses
    the demonstration by up to 180 deg, inherent to 2.14).  ``"quaternion"``: warn beyond
    ``UDE_TURN_LIMIT``.  Both quaternion kinds: DemonstrationError within ``FULL_TURN_MARGIN`` of
    a full turn from the start.  Measured on the continuous quaternion path, which does not wrap.
    """
    for i, (_, r) in enumerate(series):
        angles = _turn_angles(r)
        turn = float(angles.max())
        if kind == "matrix" and turn > np.pi - HALF_TURN_MARGIN:
            ude = (" or orientation='quaternion' (Ude et al. 2014), which reproduces turns of up to "
                   f"{np.degrees(UDE_TURN_LIMIT):.0f} deg" if turn <= UDE_TURN_LIMIT else
                   f" (orientation='quaternion', Ude et al. 2014, amplifies errors beyond "
                   f"{np.degrees(UDE_TURN_LIMIT):.0f} deg)")
            log.warning("demos[%d].orientations: the demonstration is up to %.1f deg from its goal; the "
                        "matrix DMP's log(R_g R^T) wraps at 180 deg and fails near and beyond a half "
                        "turn: use orientation='log_quaternion' (Koutras & Doulgeri 2020; linear in the "
                        "quaternion log error, stable up to a full turn)%s", i, np.degrees(turn), ude)
        if kind in QUATERNION_KINDS and angles[0] > 2.0 * np.pi - FULL_TURN_MARGIN:
            raise field_error(DemonstrationError, f"demos[{i}].orientations", f"{np.degrees(angles[0]):.6f} deg turn",
                              "the start is a full turn from the goal: the quaternion error "
                              "2 log(q_g * conj(q_0)) has no axis there (the DMP would not move); split the "
                              "demonstration into two shorter turns")
        if kind == "quaternion" and turn > UDE_TURN_LIMIT:
            log.warning("demos[%d].orientations: the demonstration is up to %.1f deg from its goal; Ude's "
                        "quaternion DMP (orientation='quaternion') amplifies errors beyond a half turn and "
                        "misses turns of more than %.0f deg by up to 180 deg: use "
                        "orientation='log_quaternion' (Koutras & Doulgeri 2020)", i, np.degrees(turn),
                        np.degrees(UDE_TURN_LIMIT))


def _fit_rotation(series, kind, n_basis, cfg: Preset, horizon, smooth) -> OrientationDmp:
    g_ = cfg.gains
    basis = Basis.make(n_basis, g_.alpha_x, horizon, cfg.placement, cfg.overlap)
    _warn_narrow_basis(basis, series, horizon, g_.alpha_x, "rotation_basis")
    errors = [(_quat_error_series(r) if kind in QUATERNION_KINDS else so3.rotation_error(r[-1], r))
              for _, r in series]
    size = float(np.linalg.norm(errors[0], axis=-1).max())
    _check_turns(series, kind)
    unit = np.abs(errors[0][0]) <= cfg.unit_tol * size
    rows = []
    for (t, r), e in zip(series, errors):
        tau = tau_for(t[-1] - t[0], horizon)
        w, dw = angular_velocity(t, r, smooth)
        if kind == "log_quaternion":  # the linear DMP on y = -gamma (.orientation_log): y' = -gamma'
            w = -so3.log_error_rate(e, w)  # from omega: more accurate than differencing y
            dw = np.gradient(w, t, axis=0, edge_order=2 if len(t) >= 3 else 1)
        f = dynamics.forcing_target(e, w, dw, tau, g_.alpha_y_dot, g_.alpha_y)
        zero = np.zeros(3)
        s, b = dynamics.scaling_terms(cfg.scaling, zero, e[0], zero, e[0], unit, g_.stiffness, learning=True)
        rows.append((phase(t - t[0], tau, g_.alpha_x), f, np.diag(s), b))
    r_ref = series[0][1]
    goal_q = _continuous_quaternions(r_ref)[-1] if kind in QUATERNION_KINDS else None
    return OrientationDmp(kind, g_, basis, _regress(rows, basis, cfg), r_ref[0].copy(), r_ref[-1].copy(),
                          cfg.scaling, unit, goal_quaternion=goal_q)


def _fit_axes(series, rotation_basis, cfg: Preset, horizon, smooth) -> OrientationDmp:
    counts = rotation_basis if isinstance(rotation_basis, (tuple, list)) else (rotation_basis,) * 3
    if len(counts) != 3:
        raise field_error(ParameterError, "rotation_basis", rotation_basis, "needs one count or three")
    counts = [_count(c, "rotation_basis", cfg.rotation_basis) for c in counts]
    angles = [(t, rotations.euler_zyx_path(r)) for t, r in series]
    size = float(np.ptp(angles[0][1], axis=0).max())
    axes = tuple(_fit_linear([(t, a[:, [j]]) for t, a in angles], (EULER_COLUMNS[j],), counts[j], cfg,
                             horizon, size, smooth, "rotation_basis") for j in range(3))
    r_ref = series[0][1]
    unit = np.array([bool(a.unit_axes[0]) for a in axes])
    return OrientationDmp("axes", cfg.gains, axes[0].basis, np.zeros((axes[0].basis.size, 3)), r_ref[0].copy(),
                          r_ref[-1].copy(), cfg.scaling, unit, axes)


def _non_finite(obj) -> bool:
    """Whether a learned part (dataclasses of arrays, tuples of them) holds a NaN or inf."""
    if is_dataclass(obj):
        return any(_non_finite(getattr(obj, f.name)) for f in fields(obj))
    if isinstance(obj, (tuple, list)):
        return any(_non_finite(v) for v in obj)
    if isinstance(obj, (np.ndarray, float)):
        return not np.all(np.isfinite(obj))
    return False


def _check_finite(learned, part: str, arrays) -> None:
    """:class:`DemonstrationError` naming ``part`` when finite data gave a non-finite DMP (overflow)."""
    if learned is not None and _non_finite(learned):
        i, peak = max(((i, float(np.abs(a).max())) for i, a in enumerate(arrays) if a is not None),
                      key=lambda item: item[1])
        raise field_error(DemonstrationError, f"demos[{i}].{part}", f"max |value| {peak:.3g}",
                          "the learned DMP is not finite (the values overflow float64 in its forcing "
                          "targets); rescale the demonstration")


# ---- public -------------------------------------------------------------------------------
def fit(demo_or_demos, n_basis=None, rotation_basis=None, orientation: str = "matrix", preset: str = "default",
        scaling: str | None = None, smooth: float | None = None, regression: str | None = None,
        **overrides) -> DmpModel:
    """Learn a :class:`DmpModel` from a demonstration or a list of them.

    Parameters
    ----------
    demo_or_demos : Demonstration or list of Demonstration
        Anything with ``t``, ``positions``, ``position_columns``, ``orientations``; the first
        sets the model's defaults.
    n_basis, rotation_basis : int, optional
        Basis functions per position dimension / of the orientation DMP (``"axes"``: one count
        or one per Euler axis); default: the preset's.
    orientation : str
        One of ``ORIENTATION_KINDS`` (module doc: which to pick).
    preset : str
        A key of :data:`PRESETS` (``"default"`` or ``"thesis"``).
    scaling, smooth, regression : optional
        Overrides of the preset: the spatial scaling (``"per_axis"``, ``"goal_shift"``,
        ``"rotodilation"``), a Savitzky-Golay window [s] for the derivatives, the weights'
        regression (``"lwr"``, thesis 2.28, or ``"global"``).
    **overrides
        Any of :data:`OVERRIDES`.

    Returns
    -------
    DmpModel
        :class:`DemonstrationError` or :class:`ParameterError` name a bad field.
    """
    overrides = dict(overrides)
    if regression is not None:
        overrides["regression"] = regression
    cfg = _preset(preset, scaling, overrides)
    if orientation not in ORIENTATION_KINDS:
        raise field_error(ParameterError, "orientation", orientation, f"must be one of {ORIENTATION_KINDS}")
    demos = list(demo_or_demos) if isinstance(demo_or_demos, (list, tuple)) else [demo_or_demos]
    if not demos:
        raise field_error(DemonstrationError, "demos", [], "need at least one demonstration")
    n_basis = _count(n_basis, "n_basis", cfg.n_basis)
    times = [_times(d, i) for i, d in enumerate(demos)]
    pos = [_array(d, "positions", i, t, ()) for i, (d, t) in enumerate(zip(demos, times))]
    rot = [_array(d, "orientations", i, t, (3, 3)) for i, (d, t) in enumerate(zip(demos, times))]
    if pos[0] is None and rot[0] is None:
        raise field_error(DemonstrationError, "demos[0].positions", None, "a demonstration needs positions or orientations")
    for i in range(1, len(demos)):
        if (pos[i] is None) != (pos[0] is None) or (rot[i] is None) != (rot[0] is None) or (
                pos[i] is not None and pos[i].shape[1] != pos[0].shape[1]):
            raise field_error(DemonstrationError, f"demos[{i}]", "parts", "must have the same parts and columns as demos[0]")
    duration = float(times[0][-1] - times[0][0])
    horizon = duration if cfg.phase_horizon is None else float(cfg.phase_horizon)
    _warn_long_horizon(preset, cfg, horizon)
    model = DmpModel(duration=duration, phase_horizon=horizon, n_samples=int(times[0].size), preset=preset,
                     regression=cfg.regression,
                     settings={"placement": cfg.placement, "overlap": cfg.overlap, "unit_tol": cfg.unit_tol,
                               "ridge": _ridge(cfg), "smooth": smooth, "n_demos": len(demos),
                               "phase_horizon_rule": "H = T" if cfg.phase_horizon is None else "fixed"})
    with np.errstate(all="ignore"):  # overflow from huge values is refused below, with the field named
        if pos[0] is not None:
            cols = tuple(getattr(demos[0], "position_columns", None) or ("x", "y", "z")[:pos[0].shape[1]])
            if len(cols) != pos[0].shape[1]:
                raise field_error(DemonstrationError, "position_columns", cols, f"needs {pos[0].shape[1]} names")
            size = float(np.ptp(pos[0], axis=0).max())
            model.translation = _fit_linear(list(zip(times, pos)), cols, n_basis, cfg, horizon, size, smooth)
        if rot[0] is not None:
            for i, r in enumerate(rot):
                rotations.check_rotations(r, f"demos[{i}].orientations")
            series = list(zip(times, rot))
            if orientation == "axes":
                model.orientation = _fit_axes(series, rotation_basis if rotation_basis is not None else cfg.rotation_basis,
                                              cfg, horizon, smooth)
            else:
                model.orientation = _fit_rotation(series, orientation, _count(rotation_basis, "rotation_basis",
                                                                               cfg.rotation_basis), cfg, horizon, smooth)
    _check_finite(model.translation, "positions", pos)
    _check_finite(model.orientation, "orientations", rot)
    log.info("fit (%s preset, %s regression, H=%.3g): %d demonstration(s), T=%.3g s, %d samples; translation %s, orientation %s",
             preset, cfg.regression, horizon, len(demos), duration, times[0].size,
             "none" if model.translation is None else f"{model.translation.dim}-D N={n_basis}",
             "none" if model.orientation is None else model.orientation.kind)
    return model
