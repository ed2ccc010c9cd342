"""Euler-angle goals of the per-axis orientation DMP (thesis 2.1.4, A.7-A.9)."""

from __future__ import annotations

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RotationMatrix

from ..dmp import rotations, so3
from .collectable import LeafSystem


def euler_near(rotation, reference) -> np.ndarray:
    """Euler ZYX angles (A.7-A.9) of ``rotation``, each shifted by a multiple of 2 pi to lie
    nearest ``reference`` (the per-axis DMP learns unwrapped angles, so a rotation is read on the
    branch the model expects; the rule of :mod:`drake_dmp.dmp.rollout`'s per-axis rollout)."""
    angles = so3.matrix_to_euler_zyx(np.asarray(rotation, dtype=float))
    return rotations.nearest_branch(angles, reference)


class EulerGoal(LeafSystem):
    """Input ``goal_orientation`` (quaternion); output ``euler_zyx`` near ``reference`` (3)."""

    def __init__(self, reference):
        super().__init__()
        self.reference = np.asarray(reference, dtype=float)
        self.quaternion_port = self.DeclareVectorInputPort("goal_orientation", 4)
        self.euler_port = self.DeclareVectorOutputPort("euler_zyx", 3, self._calc)

    def _calc(self, context, output):
        q = rotations.check_quaternions(self.quaternion_port.Eval(context), "goal_orientation")
        output.SetFromVector(euler_near(RotationMatrix(Quaternion(q)).matrix(), self.reference))
