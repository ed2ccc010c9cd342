"""The ``"log_quaternion"`` orientation DMP (Koutras & Doulgeri 2020) as Drake systems.

That DMP is a translational one on ``y = -gamma`` (``gamma = 2 log(q_g * conj(q))``, see
:mod:`drake_dmp.dmp.orientation_log`), so the builder wires a :class:`.transformation.TransformationSystem`
on ``y`` (goal 0) and this stateless system turns ``(y, y')`` into the orientation outputs:
``R = exp([y]x) R_g`` and ``omega = -J_r(gamma) gamma'``
(:func:`drake_dmp.dmp.so3.omega_from_log_error_rate`), as the numpy rollout does.
"""

from __future__ import annotations

import numpy as np

from ..dmp import so3
from ..dmp.orientation_log import log_motion
from .collectable import LeafSystem
from .rotation import _declare_orientation_outputs


class LogQuaternionCombiner(LeafSystem):
    """Inputs ``log_error`` (``y``, 3) and ``log_error_rate`` (``y'``, 3); the orientation outputs of
    :class:`.rotation.RotationalTransformationSystem` for the fixed goal rotation ``goal``."""

    def __init__(self, goal):
        super().__init__()
        self._goal = np.array(goal, dtype=float)
        self.log_port = self.DeclareVectorInputPort("log_error", 3)
        self.log_rate_port = self.DeclareVectorInputPort("log_error_rate", 3)
        _declare_orientation_outputs(self, self.rotation, self.angular_velocity, {self.all_input_ports_ticket()})

    def rotation(self, context) -> np.ndarray:
        return so3.advance_rotation(self._goal, self.log_port.Eval(context))

    def angular_velocity(self, context) -> np.ndarray:
        return so3.omega_from_log_error_rate(-self.log_port.Eval(context), -self.log_rate_port.Eval(context))

    def motion(self, log_error, log_error_rate) -> tuple[np.ndarray, np.ndarray]:
        """``(R (T, 3, 3), omega (T, 3))`` of sampled inputs ``(T, 3)`` each, in one vectorised call
        (:func:`drake_dmp.dmp.orientation_log.log_motion`, as the numpy rollout maps its samples)."""
        return log_motion(self._goal, np.array(log_error, dtype=float), np.array(log_error_rate, dtype=float))
