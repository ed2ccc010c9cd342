"""The six function-generated demonstrations of thesis section 3.1.1.

Translational (x, y, z positions, ``N_pts = 500``):

* ``"linear"``:    ``d = (1.3 t, 1.3 t, 1.3 t)``, ``N_bfs = 50``;
* ``"sine"``:      ``d = (cos 0.08 t, sin 0.12 t, -sin 0.10 t)``, ``N_bfs = 100``;
* ``"nonlinear"``: ``d_x = 0.2 cos 0.08 t + 0.9 e^{-0.02 t} + 0.16 t^2``,
  ``d_y = 0.3 sin 0.12 t + 0.85 e^{-0.02 t} + 0.2 t^2``,
  ``d_z = 0.4 sin 0.10 t + 0.8 e^{-0.02 t} + 0.24 t^2``, ``N_bfs = 100``.

Rotational (``N_dpts = 200``, ``N_dbfs = 100``): ``"euler_linear"``, ``"euler_sine"`` and
``"euler_nonlinear"`` use the same three functions as Euler ZYX angles ``(alpha, beta, gamma)``,
turned into rotation matrices ``R = Rz(alpha) Ry(beta) Rx(gamma)`` (A.5); they carry no positions.

Time range
----------
The thesis gives the functions and the sample counts but not the range of ``t``.  We sample
``t`` uniformly on ``[0, 1]`` s (``duration=1.0``), the span over which DeWolf's ``pydmps``
(which the thesis follows, DeWolf 2013) runs a DMP.  A different ``duration`` can be passed.
Over one second the ``"sine"`` x-axis barely moves (``cos 0.08 = 0.9968``): it is a case with
``g - y0 ~ 0``, which the learner must handle without dividing by zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, field_error
from .types import Demonstration


@dataclass(frozen=True)
class ThesisCase:
    """A 3.1.1 experiment: its demonstration name and the thesis's hyperparameters."""

    name: str
    kind: str  # "translation" or "rotation"
    n_basis: int  # N_bfs (translation) or N_dbfs (rotation)
    n_samples: int  # N_pts or N_dpts


_CASES = (
    ThesisCase("linear", "translation", 50, 500),
    ThesisCase("sine", "translation", 100, 500),
    ThesisCase("nonlinear", "translation", 100, 500),
    ThesisCase("euler_linear", "rotation", 100, 200),
    ThesisCase("euler_sine", "rotation", 100, 200),
    ThesisCase("euler_nonlinear", "rotation", 100, 200),
)


def thesis_cases() -> dict[str, ThesisCase]:
    """The six cases of 3.1.1 by name, in the thesis's order, with their ``N_bfs``/``N_pts``."""
    return {c.name: c for c in _CASES}


def _linear(t: np.ndarray) -> np.ndarray:
    return np.stack([1.3 * t, 1.3 * t, 1.3 * t], -1)


def _sine(t: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(0.08 * t), np.sin(0.12 * t), -np.sin(0.10 * t)], -1)


def _nonlinear(t: np.ndarray) -> np.ndarray:
    e = np.exp(-0.02 * t)
    return np.stack([0.2 * np.cos(0.08 * t) + 0.9 * e + 0.16 * t**2,
                     0.3 * np.sin(0.12 * t) + 0.85 * e + 0.2 * t**2,
                     0.4 * np.sin(0.10 * t) + 0.8 * e + 0.24 * t**2], -1)


_FUNCTIONS = {"linear": _linear, "sine": _sine, "nonlinear": _nonlinear}


def thesis_function(name: str, t) -> np.ndarray:
    """The 3.1.1 function ``name`` (without the ``euler_`` prefix) at times ``t``: ``(T, 3)``."""
    base = name.removeprefix("euler_")
    if base not in _FUNCTIONS:
        raise field_error(ParameterError, "name", name, f"unknown thesis demonstration; one of {sorted(thesis_cases())}")
    return _FUNCTIONS[base](np.asarray(t, dtype=float))


def thesis_demo(name: str, n_samples: int | None = None, duration: float = 1.0) -> Demonstration:
    """Demonstration ``name`` of 3.1.1 sampled ``n_samples`` times (default the thesis's) on ``[0, duration]``."""
    cases = thesis_cases()
    if name not in cases:
        raise field_error(ParameterError, "name", name, f"unknown thesis demonstration; one of {sorted(cases)}")
    case = cases[name]
    n = case.n_samples if n_samples is None else n_samples
    if isinstance(n, bool) or int(n) != n or n < 3:
        raise field_error(ParameterError, "n_samples", n_samples, "must be an integer >= 3")
    if not np.isfinite(duration) or duration <= 0:
        raise field_error(ParameterError, "duration", duration, "must be positive")
    t = np.linspace(0.0, float(duration), int(n))
    values = thesis_function(name, t)
    if case.kind == "translation":
        return Demonstration(t, values, name=name)
    return Demonstration.from_euler_zyx(t, angles=values, name=name)
