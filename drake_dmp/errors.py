"""Typed exceptions of drake-dmp.

Every error raised at a boundary (file load, constructor, CLI argument) is one of these, and its
message names the offending field and value, e.g. ``DemonstrationError("t: times must increase
strictly; t[4]=0.2 <= t[3]=0.2")``.  They all derive from :class:`DrakeDmpError` (and from
``ValueError`` so that generic callers can still catch them).
"""

from __future__ import annotations


class DrakeDmpError(ValueError):
    """Base class of all drake-dmp errors."""


class ParameterError(DrakeDmpError):
    """A hyperparameter or call argument is out of its domain (basis count, duration, gains...)."""


class DemonstrationError(DrakeDmpError):
    """A demonstration is malformed: NaN/inf, bad times, missing columns, non-rotations..."""


class ModelFileError(DrakeDmpError):
    """A learned-model file is corrupt, incomplete or of an unknown format version."""


class ScenarioError(DrakeDmpError):
    """A scenario (YAML) is invalid: unknown keys, negative sizes, overlapping objects..."""


class UnreachableGoalError(DrakeDmpError):
    """A commanded pose cannot be reached by the robot within its joint limits."""


def field_error(cls: type[DrakeDmpError], field: str, value, why: str) -> DrakeDmpError:
    """Build ``cls`` with the uniform message ``"<field>=<value>: <why>"``.

    NumPy values are shown as plain Python numbers and lists (``2.0``, not ``np.float64(2.0)``).
    """
    if type(value).__module__ == "numpy" and hasattr(value, "tolist"):
        value = value.tolist()
    text = repr(value)
    if len(text) > 80:
        text = text[:77] + "..."
    return cls(f"{field}={text}: {why}")
