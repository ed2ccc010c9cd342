"""Assemble the DMP's vector outputs into Drake's spatial types, ready for differential IK.

``X_WE`` (``RigidTransform``): the pose of the end-effector frame E in the world W, with
``p_WE`` from the translational DMP (columns ``x``, ``y``, ``z``; a column the DMP does not drive
keeps ``fixed_position``'s value) and ``R_WE`` from the orientation DMP (identity without one).
``V_WE`` (``SpatialVelocity``): ``[omega_WE; v_WE]`` from the same two parts.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity

from ..errors import ParameterError, field_error
from .collectable import LeafSystem
from .common import check_array

AXES = ("x", "y", "z")


class PoseAssembler(LeafSystem):
    """Inputs ``position``/``velocity`` (D, if any columns) and ``orientation`` (quaternion w, x, y, z)/
    ``angular_velocity`` (3) if ``orientation``; outputs ``pose`` (X_WE) and ``spatial_velocity`` (V_WE)."""

    def __init__(self, columns=("x", "y", "z"), orientation: bool = True, fixed_position=(0.0, 0.0, 0.0)):
        super().__init__()
        columns = tuple(columns)
        for col in columns:
            if col not in AXES:
                raise field_error(ParameterError, "columns", columns, "position columns must be x, y or z")
        self.index = [AXES.index(c) for c in columns]
        self.fixed_position = check_array("fixed_position", fixed_position, (3,))
        self.has_orientation = bool(orientation)
        dim = len(columns)
        self.position_port = self.DeclareVectorInputPort("position", dim) if dim else None
        self.velocity_port = self.DeclareVectorInputPort("velocity", dim) if dim else None
        if self.has_orientation:
            self.orientation_port = self.DeclareVectorInputPort("orientation", 4)
            self.angular_velocity_port = self.DeclareVectorInputPort("angular_velocity", 3)
        self.pose_port = self.DeclareAbstractOutputPort(
            "pose", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose)
        self.spatial_velocity_port = self.DeclareAbstractOutputPort(
            "spatial_velocity", lambda: AbstractValue.Make(SpatialVelocity()), self._calc_velocity)

    def _position(self, context) -> np.ndarray:
        p = self.fixed_position.copy()
        if self.position_port is not None:
            p[self.index] = self.position_port.Eval(context)
        return p

    def _calc_pose(self, context, value):
        if self.has_orientation:
            q = np.asarray(self.orientation_port.Eval(context), dtype=float)
            rotation = RotationMatrix(Quaternion(q / np.linalg.norm(q)))
        else:
            rotation = RotationMatrix()
        value.set_value(RigidTransform(rotation, self._position(context)))

    def _calc_velocity(self, context, value):
        v = np.zeros(3)
        if self.velocity_port is not None:
            v[self.index] = self.velocity_port.Eval(context)
        w = np.asarray(self.angular_velocity_port.Eval(context)) if self.has_orientation else np.zeros(3)
        value.set_value(SpatialVelocity(w=w, v=v))
