"""Orientation goals: user input to rotation matrices, and Euler goals for the per-axis DMP."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from ..dmp import so3
from ..errors import ParameterError, field_error


def as_rotation(field: str, value) -> np.ndarray:
    """A 3x3 rotation matrix, or a (w, x, y, z) quaternion, as a rotation matrix."""
    arr = np.asarray(value, dtype=float)
    if arr.shape == (4,):
        return so3.quat_to_matrix(so3.check_quaternions(arr, field))
    if arr.shape == (3, 3):
        return so3.check_rotations(arr, field)
    raise field_error(ParameterError, field, arr.shape, "must be a 3x3 rotation matrix or a (w, x, y, z) quaternion")


def euler_goal_near(rotation, reference) -> np.ndarray:
    """Euler ZYX angles (A.7-A.9) of ``rotation``, each shifted by a multiple of 2 pi to lie
    nearest ``reference`` (the per-axis DMP learns unwrapped angles, so a goal given as a rotation
    is read on the same branch as the demonstrated one)."""
    angles = so3.matrix_to_euler_zyx(np.asarray(rotation, dtype=float))
    reference = np.asarray(reference, dtype=float)
    return angles + 2.0 * np.pi * np.round((reference - angles) / (2.0 * np.pi))


class EulerGoal(LeafSystem):
    """Input ``goal_orientation`` (quaternion); output ``euler_zyx`` near ``reference`` (3)."""

    def __init__(self, reference):
        super().__init__()
        self.reference = np.asarray(reference, dtype=float)
        self.quaternion_port = self.DeclareVectorInputPort("goal_orientation", 4)
        self.euler_port = self.DeclareVectorOutputPort("euler_zyx", 3, self._calc)

    def _calc(self, context, output):
        q = so3.check_quaternions(self.quaternion_port.Eval(context), "goal_orientation")
        output.SetFromVector(euler_goal_near(so3.quat_to_matrix(q), self.reference))
