"""The learned model: gains, basis, weights, demonstrated start/goal/duration, and its file.

A :class:`DmpModel` holds an optional :class:`TranslationDmp` (any number of position
dimensions) and an optional :class:`OrientationDmp` (rotation matrix, unit quaternion or
per-axis Euler DMP).  ``model.rollout(...)`` regenerates the motion (see :mod:`.rollout`);
``model.save(path)`` writes a versioned, human-readable JSON file atomically and
:func:`load` reads it back, raising :class:`~drake_dmp.errors.ModelFileError` naming the field
when the file is corrupt, incomplete or of another format version.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ModelFileError, field_error
from ..fileio import atomic_output, plain
from . import dynamics, rotations, so3
from .basis import PLACEMENTS, centers_and_widths

FORMAT = "drake-dmp-model"
FORMAT_VERSION = 1
ORIENTATION_KINDS = ("matrix", "quaternion", "axes", "log_quaternion")
QUATERNION_KINDS = ("quaternion", "log_quaternion")  # error 2 log(q_g * conj(q)) on S^3, goal_quaternion


@dataclass(frozen=True)
class Gains:
    """Gains of 2.3/2.14 (thesis section 2.3: 25, 4, 1, after Schaal 2003 and Ude 2014)."""

    alpha_y_dot: float = 25.0
    alpha_y: float = 4.0
    alpha_x: float = 1.0

    @property
    def stiffness(self) -> float:
        """``K = alpha_y_dot * alpha_y``, the spring constant of the transformation system."""
        return self.alpha_y_dot * self.alpha_y


@dataclass(eq=False)  # holds arrays: compare with to_dict() or numpy
class Basis:
    """Gaussian basis in phase: centres ``c_k`` and width coefficients ``h_k`` (2.4, 2.6, 2.7)."""

    centers: np.ndarray
    widths: np.ndarray
    placement: str = "even"

    @classmethod
    def make(cls, n_basis: int, alpha_x: float, horizon: float, placement: str = "even",
             overlap: float | None = None) -> Basis:
        kwargs = {} if overlap is None else {"overlap": overlap}
        c, h = centers_and_widths(n_basis, alpha_x, horizon, placement, **kwargs)
        return cls(c, h, placement)

    @property
    def size(self) -> int:
        return int(np.size(self.centers))


@dataclass(eq=False)  # holds arrays: compare with to_dict() or numpy
class TranslationDmp:
    """A translational DMP over ``len(columns)`` dimensions (2.3, 2.4, 2.11, 2.12)."""

    columns: tuple[str, ...]
    gains: Gains
    basis: Basis
    weights: np.ndarray  # (N, D)
    start: np.ndarray  # (D,) demonstrated y0
    goal: np.ndarray  # (D,) demonstrated g
    scaling: str = "per_axis"
    unit_axes: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))  # (D,)

    @property
    def dim(self) -> int:
        return len(self.columns)

    def scaling_terms(self, start, goal) -> tuple[np.ndarray, np.ndarray]:
        """``(S, b)`` of the forcing term for a movement from ``start`` to ``goal``."""
        return dynamics.scaling_terms(self.scaling, start, goal, self.start, self.goal,
                                      self.unit_axes, self.gains.stiffness)


@dataclass(eq=False)  # holds arrays: compare with to_dict() or numpy
class OrientationDmp:
    """An orientation DMP (2.14-2.23).

    ``kind="matrix"``: state ``R`` on SO(3), error ``gamma = log(R_g R^T)``;
    ``kind="quaternion"``: Ude et al. 2014, error ``2 log(q_g * conj(q))`` on the continuous
    quaternion (may exceed pi, unlike the matrix log); ``goal_quaternion`` is the demonstrated
    goal on the demonstration's continuous quaternion path from ``matrix_to_quat(start)``, which
    tells a turn beyond a half turn from its short complement (see :func:`.so3.goal_quaternion`);
    ``kind="log_quaternion"``: Koutras & Doulgeri 2020, the same error and goal as
    ``"quaternion"`` but the DMP is the translation's linear system on ``y = -gamma`` itself
    (see :mod:`.orientation_log`); it stays accurate where the error exceeds pi;
    ``kind="axes"``: thesis 2.1.4 (last paragraphs), the ZYX Euler components as three separate
    1-D DMPs in ``axes`` (each with its own basis), on unwrapped angles; ``weights``/``basis``
    are then unused.
    """

    kind: str
    gains: Gains
    basis: Basis
    weights: np.ndarray  # (N, 3)
    start: np.ndarray  # (3, 3) R_0
    goal: np.ndarray  # (3, 3) R_g
    scaling: str = "per_axis"
    unit_axes: np.ndarray = field(default_factory=lambda: np.zeros(3, bool))
    axes: tuple[TranslationDmp, TranslationDmp, TranslationDmp] | None = None
    goal_quaternion: np.ndarray | None = None  # (4,), QUATERNION_KINDS only

    def log_view(self) -> TranslationDmp:
        """The ``"log_quaternion"`` kind as the translational DMP it is, on ``y = -gamma``
        (:mod:`.orientation_log`): demonstrated start ``-gamma_0``, goal 0, the same weights, and
        scaling terms equal to :meth:`scaling_terms` for a movement from ``-gamma_0`` to 0."""
        return TranslationDmp(("y_x", "y_y", "y_z"), self.gains, self.basis, self.weights, -self.displacement(),
                              np.zeros(3), self.scaling, np.asarray(self.unit_axes, bool))

    def turn(self) -> np.ndarray | None:
        """The demonstrated turn ``q_g * conj(q_0)`` on S^3 (quaternion kind with a stored goal)."""
        if self.kind not in QUATERNION_KINDS or self.goal_quaternion is None:
            return None
        return so3.relative_quaternion(self.goal_quaternion, rotations.matrix_to_quat(self.start))

    def quaternions(self, start_r=None, goal_r=None) -> tuple[np.ndarray, np.ndarray]:
        """``(q_0, q_g)`` of a movement: ``q_0`` with ``w >= 0``, ``q_g`` signed by :func:`.so3.goal_quaternion`."""
        r0 = self.start if start_r is None else np.asarray(start_r, float)
        rg = self.goal if goal_r is None else np.asarray(goal_r, float)
        q0 = rotations.matrix_to_quat(r0)
        return q0, so3.goal_quaternion(q0, rotations.matrix_to_quat(rg), self.turn())

    def displacement(self, start_r=None, goal_r=None) -> np.ndarray:
        """The initial error of a movement, the ``D`` of 2.15: ``log(R_g R_0^T)`` (norm <= pi), or
        for the quaternion kind ``2 log(q_g * conj(q_0))`` (norm up to 2 pi, Ude et al. 2014)."""
        if self.kind in QUATERNION_KINDS:
            q0, qg = self.quaternions(start_r, goal_r)
            return so3.quat_error(qg, q0)
        r0 = self.start if start_r is None else np.asarray(start_r, float)
        rg = self.goal if goal_r is None else np.asarray(goal_r, float)
        return so3.rotation_error(rg, r0)

    def scaling_terms(self, start_r, goal_r) -> tuple[np.ndarray, np.ndarray]:
        """``(S, b)`` with the rotation vector ``log(R_g R_0^T)`` as the displacement."""
        zero = np.zeros(3)
        return dynamics.scaling_terms(self.scaling, zero, self.displacement(start_r, goal_r),
                                      zero, self.displacement(), self.unit_axes,
                                      self.gains.stiffness)


@dataclass(eq=False)  # holds arrays: compare with to_dict() or numpy
class Trajectory:
    """A sampled motion: positions/velocities/accelerations and/or orientations."""

    t: np.ndarray
    positions: np.ndarray | None = None
    velocities: np.ndarray | None = None
    accelerations: np.ndarray | None = None
    orientations: np.ndarray | None = None  # (T, 3, 3)
    angular_velocities: np.ndarray | None = None  # (T, 3), world frame
    position_columns: tuple[str, ...] = ()

    @property
    def quaternions(self) -> np.ndarray | None:
        """``(T, 4)`` unit quaternions ``(w, x, y, z)`` with continuous signs."""
        if self.orientations is None:
            return None
        return rotations.quaternion_path(self.orientations)

    @property
    def euler_zyx(self) -> np.ndarray | None:
        """``(T, 3)`` Euler ZYX angles ``(alpha, beta, gamma)`` (A.7-A.9), unwrapped in time."""
        if self.orientations is None:
            return None
        return rotations.euler_zyx_path(self.orientations)


# --------------------------------------------------------------------------------------------
@dataclass(eq=False)  # holds arrays: compare with to_dict() or numpy
class DmpModel:
    """A learned DMP: translation and/or orientation parts sharing one time base.

    ``duration`` is the demonstrated ``T`` (s), ``phase_horizon`` the canonical time ``H`` it
    maps onto (``tau = T / H``, see :mod:`.phase`), ``n_samples`` the demonstrated sample count.
    """

    duration: float
    phase_horizon: float
    n_samples: int
    translation: TranslationDmp | None = None
    orientation: OrientationDmp | None = None
    preset: str = "default"
    settings: dict = field(default_factory=dict)
    regression: str = "lwr"  # how the weights were fitted (.lwr.REGRESSIONS); files without it: "lwr"

    def rollout(self, start=None, goal=None, start_orientation=None, goal_orientation=None,
                duration=None, samples=None, start_velocity=None, start_angular_velocity=None,
                method=None, substeps=None) -> Trajectory:
        """Regenerate the motion; see :func:`drake_dmp.dmp.rollout.rollout`."""
        from .rollout import rollout

        return rollout(self, start=start, goal=goal, start_orientation=start_orientation,
                       goal_orientation=goal_orientation, duration=duration, samples=samples,
                       start_velocity=start_velocity,
                       start_angular_velocity=start_angular_velocity, method=method,
                       substeps=substeps)

    def tau(self, duration: float | None = None) -> float:
        return float(self.duration if duration is None else duration) / self.phase_horizon

    # ---- file ---------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"format": FORMAT, "format_version": FORMAT_VERSION,
                "duration": float(self.duration), "phase_horizon": float(self.phase_horizon),
                "n_samples": int(self.n_samples), "preset": self.preset,
                "regression": self.regression, "settings": plain(self.settings),
                "translation": None if self.translation is None else _translation_dict(self.translation),
                "orientation": None if self.orientation is None else _orientation_dict(self.orientation)}

    @classmethod
    def from_dict(cls, data) -> DmpModel:
        if not isinstance(data, dict):
            raise field_error(ModelFileError, "model", type(data).__name__, "must be a JSON object")
        if data.get("format") != FORMAT:
            raise field_error(ModelFileError, "format", data.get("format"), f"expected {FORMAT!r}")
        if data.get("format_version") != FORMAT_VERSION:
            raise field_error(ModelFileError, "format_version", data.get("format_version"),
                              f"this drake-dmp reads version {FORMAT_VERSION}")
        r = _Reader(data, "")
        model = cls(duration=r.positive("duration"), phase_horizon=r.positive("phase_horizon"),
                    n_samples=r.integer("n_samples", 2), preset=r.text("preset"),
                    settings=r.get("settings", dict), regression=_regression_from(data))
        if data.get("translation") is not None:
            model.translation = _translation_from(_Reader(r.get("translation", dict), "translation."))
        if data.get("orientation") is not None:
            model.orientation = _orientation_from(_Reader(r.get("orientation", dict), "orientation."))
        if model.translation is None and model.orientation is None:
            raise field_error(ModelFileError, "translation", None, "a model needs translation or orientation")
        return model

    def save(self, path) -> Path:
        """Write the model as JSON atomically (temporary file in the same folder + ``os.replace``)."""
        path = Path(path)
        text = json.dumps(self.to_dict(), indent=1)
        with atomic_output(path) as fh:
            fh.write(text)
        return path


def load(path) -> DmpModel:
    """Read a model written by :meth:`DmpModel.save`."""
    path = Path(path)
    try:
        text = path.read_text()
    except UnicodeDecodeError as exc:
        raise field_error(ModelFileError, "model", str(path), f"is not a text file ({exc.reason})")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise field_error(ModelFileError, "model", str(path), f"is not valid JSON ({exc.msg}, line {exc.lineno})")
    return DmpModel.from_dict(data)


# ---- serialisation helpers ------------------------------------------------------------------
def _gains_dict(g: Gains) -> dict:
    return {"alpha_y_dot": g.alpha_y_dot, "alpha_y": g.alpha_y, "alpha_x": g.alpha_x}


def _basis_dict(b: Basis) -> dict:
    return {"placement": b.placement, "centers": b.centers.tolist(), "widths": b.widths.tolist()}


def _translation_dict(p: TranslationDmp) -> dict:
    return {"columns": list(p.columns), "gains": _gains_dict(p.gains), "basis": _basis_dict(p.basis),
            "weights": np.asarray(p.weights).tolist(), "start": np.asarray(p.start).tolist(),
            "goal": np.asarray(p.goal).tolist(), "scaling": p.scaling,
            "unit_axes": np.asarray(p.unit_axes, bool).tolist()}


def _orientation_dict(p: OrientationDmp) -> dict:
    return {"kind": p.kind, "gains": _gains_dict(p.gains), "basis": _basis_dict(p.basis),
            "weights": np.asarray(p.weights).tolist(), "start": np.asarray(p.start).tolist(),
            "goal": np.asarray(p.goal).tolist(), "scaling": p.scaling,
            "unit_axes": np.asarray(p.unit_axes, bool).tolist(),
            "axes": None if p.axes is None else [_translation_dict(a) for a in p.axes],
            "goal_quaternion": None if p.goal_quaternion is None else np.asarray(p.goal_quaternion).tolist()}


class _Reader:
    """Typed access to one JSON object; every failure names the dotted field."""

    def __init__(self, data: dict, prefix: str):
        self.data, self.prefix = data, prefix

    def get(self, key: str, kind=None):
        name = self.prefix + key
        if key not in self.data:
            raise field_error(ModelFileError, name, None, "missing field")
        value = self.data[key]
        if kind is not None and not isinstance(value, kind):
            raise field_error(ModelFileError, name, value, f"must be a {kind.__name__}")
        return value

    def text(self, key: str) -> str:
        return self.get(key, str)

    def number(self, key: str) -> float:
        value = self.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
            raise field_error(ModelFileError, self.prefix + key, value, "must be a finite number")
        return float(value)

    def positive(self, key: str) -> float:
        value = self.number(key)
        if value <= 0:
            raise field_error(ModelFileError, self.prefix + key, value, "must be positive")
        return value

    def integer(self, key: str, minimum: int) -> int:
        value = self.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise field_error(ModelFileError, self.prefix + key, value, f"must be an integer >= {minimum}")
        return value

    def array(self, key: str, shape: tuple, dtype=float) -> np.ndarray:
        value = self.get(key)
        try:
            arr = np.asarray(value, dtype=dtype)
        except (TypeError, ValueError):
            raise field_error(ModelFileError, self.prefix + key, value, "must be a numeric array")
        if arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape)):
            raise field_error(ModelFileError, self.prefix + key, arr.shape, f"expected shape {shape}")
        if dtype is float and not np.all(np.isfinite(arr)):
            raise field_error(ModelFileError, self.prefix + key, "NaN/inf", "must be finite")
        return arr

    def sub(self, key: str) -> _Reader:
        return _Reader(self.get(key, dict), f"{self.prefix}{key}.")


def _gains_from(r: _Reader) -> Gains:
    return Gains(r.positive("alpha_y_dot"), r.positive("alpha_y"), r.positive("alpha_x"))


def _basis_from(r: _Reader) -> Basis:
    c = r.array("centers", (None,))
    placement = r.text("placement")
    if placement not in PLACEMENTS:
        raise field_error(ModelFileError, r.prefix + "placement", placement, f"must be one of {PLACEMENTS}")
    return Basis(c, r.array("widths", (c.size,)), placement)


def _regression_from(data: dict) -> str:
    """The optional ``regression`` field: written since the global regression exists; absent = LWR."""
    from .lwr import REGRESSIONS

    value = data.get("regression", "lwr")
    if value not in REGRESSIONS:
        raise field_error(ModelFileError, "regression", value, f"must be one of {REGRESSIONS}")
    return value


def _scaling_from(r: _Reader) -> str:
    mode = r.text("scaling")
    if mode not in dynamics.SCALINGS:
        raise field_error(ModelFileError, r.prefix + "scaling", mode, f"must be one of {dynamics.SCALINGS}")
    return mode


def _translation_from(r: _Reader) -> TranslationDmp:
    columns = tuple(r.get("columns", list))
    if not columns or not all(isinstance(c, str) for c in columns):
        raise field_error(ModelFileError, r.prefix + "columns", columns, "must be a non-empty list of names")
    d = len(columns)
    basis = _basis_from(r.sub("basis"))
    return TranslationDmp(columns, _gains_from(r.sub("gains")), basis,
                          r.array("weights", (basis.size, d)), r.array("start", (d,)),
                          r.array("goal", (d,)), _scaling_from(r), r.array("unit_axes", (d,), bool))


def _orientation_from(r: _Reader) -> OrientationDmp:
    kind = r.text("kind")
    if kind not in ORIENTATION_KINDS:
        raise field_error(ModelFileError, r.prefix + "kind", kind, f"must be one of {ORIENTATION_KINDS}")
    basis = _basis_from(r.sub("basis"))
    start, goal = r.array("start", (3, 3)), r.array("goal", (3, 3))
    for name, mat in (("start", start), ("goal", goal)):
        if rotations.orthonormality_error(mat) > 1e-6 or np.linalg.det(mat) < 0:
            raise field_error(ModelFileError, r.prefix + name, mat.round(4).tolist(), "is not a rotation matrix")
    axes = None
    if kind == "axes":
        raw = r.get("axes", list)
        if len(raw) != 3:
            raise field_error(ModelFileError, r.prefix + "axes", len(raw), "needs three 1-D DMPs")
        axes = tuple(_translation_from(_Reader(a if isinstance(a, dict) else {}, f"{r.prefix}axes[{i}]."))
                     for i, a in enumerate(raw))
    goal_q = None  # optional: files written before it existed take the shortest way (w >= 0)
    if kind in QUATERNION_KINDS and r.data.get("goal_quaternion") is not None:
        goal_q = r.array("goal_quaternion", (4,))
        if abs(np.linalg.norm(goal_q) - 1.0) > 1e-6 or not np.allclose(rotations.quat_to_matrix(goal_q), goal, atol=1e-6):
            raise field_error(ModelFileError, r.prefix + "goal_quaternion", goal_q.tolist(),
                              "must be a unit quaternion of the goal rotation")
    return OrientationDmp(kind, _gains_from(r.sub("gains")), basis, r.array("weights", (basis.size, 3)),
                          start, goal, _scaling_from(r), r.array("unit_axes", (3,), bool), axes, goal_q)
