"""The parts of a learned DMP: gains, Gaussian basis, translation and orientation primitives.

Orientation kinds (:data:`ORIENTATION_KINDS`): ``"matrix"`` (thesis 2.14, error ``log(R_g R^T)``,
fails near a half turn), ``"quaternion"`` (Ude et al. 2014, keeps turns up to ~330 deg),
``"log_quaternion"`` (Koutras & Doulgeri 2020, linear in the log error, up to a full turn) and
``"axes"`` (three 1-D Euler ZYX DMPs, thesis 2.1.4).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import dynamics, rotations, so3
from .basis import centers_and_widths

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
