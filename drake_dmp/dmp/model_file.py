"""The model file: a versioned, human-readable JSON object, written atomically.

:func:`model_to_dict` and :func:`model_fields` are the two directions of the format;
:func:`write_json` / :func:`read_json` the file.  Every failure while reading is a
:class:`~drake_dmp.errors.ModelFileError` naming the dotted field and its value.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..errors import ModelFileError, field_error
from ..fileio import atomic_output, plain
from . import dynamics, rotations
from .basis import PLACEMENTS
from .lwr import REGRESSIONS
from .primitives import ORIENTATION_KINDS, QUATERNION_KINDS, Basis, Gains, OrientationDmp, TranslationDmp

FORMAT = "drake-dmp-model"
FORMAT_VERSION = 1


def model_to_dict(model) -> dict:
    """The JSON object of a :class:`~.model.DmpModel`."""
    return {"format": FORMAT, "format_version": FORMAT_VERSION,
            "duration": float(model.duration), "phase_horizon": float(model.phase_horizon),
            "n_samples": int(model.n_samples), "preset": model.preset,
            "regression": model.regression, "settings": plain(model.settings),
            "translation": None if model.translation is None else _translation_dict(model.translation),
            "orientation": None if model.orientation is None else _orientation_dict(model.orientation)}


def model_fields(data) -> dict:
    """The keyword arguments of :class:`~.model.DmpModel` read from a JSON object, validated."""
    if not isinstance(data, dict):
        raise field_error(ModelFileError, "model", type(data).__name__, "must be a JSON object")
    if data.get("format") != FORMAT:
        raise field_error(ModelFileError, "format", data.get("format"), f"expected {FORMAT!r}")
    if data.get("format_version") != FORMAT_VERSION:
        raise field_error(ModelFileError, "format_version", data.get("format_version"),
                          f"this drake-dmp reads version {FORMAT_VERSION}")
    r = _Reader(data, "")
    fields = {"duration": r.positive("duration"), "phase_horizon": r.positive("phase_horizon"),
              "n_samples": r.integer("n_samples", 2), "preset": r.text("preset"),
              "settings": r.get("settings", dict), "regression": _regression_from(data),
              "translation": None, "orientation": None}
    if data.get("translation") is not None:
        fields["translation"] = _translation_from(_Reader(r.get("translation", dict), "translation."))
    if data.get("orientation") is not None:
        fields["orientation"] = _orientation_from(_Reader(r.get("orientation", dict), "orientation."))
    if fields["translation"] is None and fields["orientation"] is None:
        raise field_error(ModelFileError, "translation", None, "a model needs translation or orientation")
    return fields


def write_json(data: dict, path) -> Path:
    """Write ``data`` to ``path`` atomically (a temporary file in the same folder, then ``os.replace``)."""
    path = Path(path)
    text = json.dumps(data, indent=1)
    with atomic_output(path) as fh:
        fh.write(text)
    return path


def read_json(path):
    """The JSON value in ``path``; :class:`ModelFileError` if it is not a text file of valid JSON."""
    path = Path(path)
    try:
        text = path.read_text()
    except UnicodeDecodeError as exc:
        raise field_error(ModelFileError, "model", str(path), f"is not a text file ({exc.reason})")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise field_error(ModelFileError, "model", str(path), f"is not valid JSON ({exc.msg}, line {exc.lineno})")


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
    """The optional ``regression`` field (absent in older files: LWR)."""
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
