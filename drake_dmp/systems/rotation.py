"""Orientation DMPs on SO(3) as LeafSystems (thesis 2.1.4, eq. 2.14-2.23; Ude et al. 2014).

:class:`RotationalTransformationSystem` integrates

``tau^2 d(omega)/dt = alpha_y_dot (alpha_y gamma - tau omega) + F``,  ``dR/dt = [omega]x R``,

with ``gamma = log(R_g R^T)`` (2.14, :func:`drake_dmp.dmp.so3.rotation_error`) for the matrix
DMP, or Ude et al.'s (2014) ``gamma = 2 log(q_g * conj(q))`` on the continuous quaternion (the
goal's sign chosen once per goal by :func:`drake_dmp.dmp.so3.goal_quaternion` from the start and
the demonstrated ``turn``, so the error may exceed pi) for the quaternion DMP, exactly as
:mod:`drake_dmp.dmp.rollout` does.  The acceleration is
:func:`drake_dmp.dmp.dynamics.transformation_acceleration`, the function the learner inverts (2.16).

State:

* continuous mode: a quaternion (4) and ``omega`` (3); ``dq/dt = 1/2 [0, omega] * q`` keeps
  ``|q|`` constant along the exact flow and the outputs use the normalised ``q``, so the rotation
  matrix is orthonormal to rounding whatever the integrator's error;
* discrete mode (the thesis's update): ``omega <- omega + a dt`` (2.21), then
  ``R <- exp(dt [omega]x) R`` (2.23) with state ``R`` (9, row-major) for the matrix DMP, or
  ``q <- exp(dt omega / 2) * q`` (normalised) for the quaternion DMP.

:class:`EulerAxesCombiner` turns the per-axis DMP of the thesis (three 1-D transformation systems
on Euler ZYX angles, A.5) into the same orientation outputs.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.common.value import AbstractValue
from pydrake.math import RollPitchYaw, RotationMatrix
from pydrake.systems.framework import BasicVector, ValueProducer

from ..dmp import rotations, so3
from ..dmp.dynamics import thesis_step, transformation_acceleration
from ..dmp.rollout import omega_from_euler_rates
from ..errors import ParameterError, field_error
from .collectable import LeafSystem, weak_method
from .common import (
    TransformationDynamics,
    check_array,
    check_positive,
    check_thesis_step,
    check_time_step,
    optional_tau,
)

ERRORS = ("matrix", "quaternion")


def _declare_orientation_outputs(system, rotation_of, omega_of, prerequisites):
    """The four orientation outputs shared by both systems below, from two context functions."""
    system.orientation_port = system.DeclareVectorOutputPort(
        "orientation", 4, lambda c, o: o.SetFromVector(RotationMatrix(rotation_of(c)).ToQuaternion().wxyz()), prerequisites)
    system.rotation_matrix_port = system.DeclareVectorOutputPort(
        "rotation_matrix", 9, lambda c, o: o.SetFromVector(rotation_of(c).reshape(9)), prerequisites)
    system.angular_velocity_port = system.DeclareVectorOutputPort(
        "angular_velocity", 3, lambda c, o: o.SetFromVector(omega_of(c)), prerequisites)
    system.euler_zyx_port = system.DeclareVectorOutputPort(
        "euler_zyx", 3, lambda c, o: o.SetFromVector(so3.matrix_to_euler_zyx(rotation_of(c))),
        prerequisites)


class RotationalTransformationSystem(LeafSystem):
    """Inputs ``goal`` (quaternion w, x, y, z), ``forcing`` (3), ``temporal_scale`` (optional).

    ``start`` and ``goal`` are rotation matrices (``goal`` is used while the input is not
    connected); ``dynamics`` holds the gains, ``tau`` and the time mode; ``error`` is ``"matrix"``
    (2.14) or ``"quaternion"`` (Ude et al.); ``turn`` is the quaternion DMP's demonstrated turn
    (``OrientationDmp.turn()``).  Outputs ``orientation`` (unit quaternion, ``w >= 0``),
    ``rotation_matrix`` (9, row-major), ``angular_velocity`` (world frame, ``dR/dt = [omega]x R``),
    ``euler_zyx`` (A.7-A.9) and ``angular_acceleration``.
    """

    def __init__(self, start, goal=None, dynamics: TransformationDynamics | None = None,
                 start_angular_velocity=None, error: str = "matrix", turn=None):
        alpha_y_dot, alpha_y, tau, time_step = dc.astuple(dynamics or TransformationDynamics())
        super().__init__()
        r0 = rotations.check_rotations(check_array("start_orientation", start, (3, 3)), "start_orientation")
        rg = r0 if goal is None else rotations.check_rotations(check_array("goal_orientation", goal, (3, 3)),
                                                          "goal_orientation")
        omega0 = np.zeros(3) if start_angular_velocity is None else check_array(
            "start_angular_velocity", start_angular_velocity, (3,))
        if error not in ERRORS:
            raise field_error(ParameterError, "error", error, f"must be one of {ERRORS}")
        self.error = error
        # the demonstrated turn q_gd * conj(q_0d) (quaternion error only): beyond a half turn it
        # makes goals be reached the long way round, as demonstrated (so3.goal_quaternion)
        self.turn = None if turn is None else check_array("turn", turn, (4,))
        self.alpha_y_dot = check_positive("alpha_y_dot", alpha_y_dot)
        self.alpha_y = check_positive("alpha_y", alpha_y)
        self.tau = check_positive("tau", tau)
        self.time_step = check_time_step(time_step)
        check_thesis_step(self.time_step, self.tau, self.alpha_y_dot, self.alpha_y)
        self._q0 = RotationMatrix(r0).ToQuaternion().wxyz()
        self.default_goal = RotationMatrix(rg).ToQuaternion().wxyz()
        self._goal_matrix = rg
        self.goal_port = self.DeclareVectorInputPort("goal", 4)
        self.forcing_port = self.DeclareVectorInputPort("forcing", 3)
        self.temporal_scale_port = self.DeclareVectorInputPort("temporal_scale", 1)
        # the state holds a quaternion except in the thesis update of the matrix DMP
        self._matrix_state = self.time_step is not None and error == "matrix"
        head = r0.reshape(9) if self._matrix_state else self._q0
        if self.time_step is None:
            self.DeclareContinuousState(BasicVector(np.concatenate([head, omega0])))
        else:
            self.DeclareDiscreteState(np.concatenate([head, omega0]))
            self.DeclarePeriodicDiscreteUpdateEvent(self.time_step, 0.0, self._discrete_update)
        self._rotation_cache = self.DeclareCacheEntry(
            "rotation matrix of the state", ValueProducer(
                allocate=lambda: AbstractValue.Make(np.eye(3)), calc=weak_method(self._calc_rotation)),
            {self.all_state_ticket()})
        self._goal_cache = self.DeclareCacheEntry(
            "goal rotation (9, row-major) and quaternion (4)", ValueProducer(
                allocate=lambda: AbstractValue.Make(np.zeros(13)), calc=weak_method(self._calc_goal)),
            {self.goal_port.ticket()})
        _declare_orientation_outputs(self, self.rotation, self.angular_velocity, {self.all_state_ticket()})
        self.angular_acceleration_port = self.DeclareVectorOutputPort(
            "angular_acceleration", 3, lambda c, o: o.SetFromVector(self.angular_acceleration(c)))

    # --- state access (cached: each is computed once per context change) ----------------------
    def _state(self, context) -> np.ndarray:
        if self.time_step is None:
            return context.get_continuous_state_vector().CopyToVector()
        return context.get_discrete_state(0).CopyToVector()

    def quaternion(self, context) -> np.ndarray:
        """The unit quaternion of the state (continuous mode stores it unnormalised)."""
        if self._matrix_state:
            return RotationMatrix(self.rotation(context)).ToQuaternion().wxyz()
        q = self._state(context)[:4]
        return q / np.linalg.norm(q)

    def _calc_rotation(self, context, value):
        if self._matrix_state:
            value.set_value(self._state(context)[:9].reshape(3, 3))
        else:
            value.set_value(rotations.quat_to_matrix(self.quaternion(context)))  # per derivative: the plain-float path

    def rotation(self, context) -> np.ndarray:
        return self._rotation_cache.Eval(context)

    def angular_velocity(self, context) -> np.ndarray:
        return self._state(context)[-3:]

    # --- dynamics -----------------------------------------------------------------------------
    def _calc_goal(self, context, value):
        if self.goal_port.HasValue(context):
            q = rotations.check_quaternions(self.goal_port.Eval(context), "goal_orientation")
            matrix = RotationMatrix(Quaternion(q)).matrix()
        else:  # the constructor's matrix itself, not its round trip through a quaternion
            q, matrix = self.default_goal, self._goal_matrix
        q = so3.goal_quaternion(self._q0, q, self.turn)  # Ude's error on S^3: which way round
        value.set_value(np.concatenate([matrix.reshape(9), q]))

    def rotation_error(self, context, state=None) -> np.ndarray:
        """``gamma`` of 2.14 (matrix) or Ude et al.'s quaternion error, at the context's state
        (``state``: the context's state vector, if the caller has already copied it)."""
        goal = self._goal_cache.Eval(context)
        if self.error == "quaternion":
            return so3.quat_error(goal[9:], (self._state(context) if state is None else state)[:4])
        return so3.rotation_error(goal[:9].reshape(3, 3), self.rotation(context))

    def angular_acceleration(self, context, state=None) -> np.ndarray:
        """``d(omega)/dt`` of 2.14 / 2.20."""
        state = self._state(context) if state is None else state
        tau = optional_tau(self.temporal_scale_port, context, self.tau)
        return transformation_acceleration(self.rotation_error(context, state), state[-3:],
                                           self.forcing_port.Eval(context), tau,
                                           self.alpha_y_dot, self.alpha_y)

    def DoCalcTimeDerivatives(self, context, derivatives):
        state = self._state(context)
        q_dot = so3.quat_rate(state[:4], state[4:])  # dR/dt = [omega]x R on the quaternion
        derivatives.get_mutable_vector().SetFromVector(
            np.concatenate([q_dot, self.angular_acceleration(context, state)]))

    def _discrete_update(self, context, discrete_state):
        state = self._state(context)
        acc = self.angular_acceleration(context, state)
        if self._matrix_state:  # 2.21, then 2.23
            head, omega = thesis_step(state[:9].reshape(3, 3), state[-3:], acc, self.time_step,
                                      so3.advance_rotation)
            head = head.reshape(9)
        else:  # 2.21, then 2.23 on S^3
            head, omega = thesis_step(state[:4], state[-3:], acc, self.time_step, so3.advance_quaternion)
        discrete_state.get_mutable_vector(0).SetFromVector(np.concatenate([head, omega]))


class EulerAxesCombiner(LeafSystem):
    """Per-axis orientation DMP: Euler ZYX angles and rates in, the orientation outputs out.

    Inputs ``euler_zyx`` (alpha, beta, gamma of A.5, as the three 1-D DMPs produce them,
    unwrapped) and ``euler_zyx_rates``.  Outputs as :class:`RotationalTransformationSystem`
    (``euler_zyx`` re-extracted from the matrix, so in the principal range of A.7-A.9); the
    angular velocity is :func:`drake_dmp.dmp.rollout.omega_from_euler_rates`.
    """

    def __init__(self):
        super().__init__()
        self.angles_port = self.DeclareVectorInputPort("euler_zyx", 3)
        self.rates_port = self.DeclareVectorInputPort("euler_zyx_rates", 3)
        prerequisites = {self.all_input_ports_ticket()}
        _declare_orientation_outputs(self, self.rotation, self.angular_velocity, prerequisites)

    def rotation(self, context) -> np.ndarray:
        return RollPitchYaw(self.angles_port.Eval(context)[::-1]).ToRotationMatrix().matrix()

    def angular_velocity(self, context) -> np.ndarray:
        return omega_from_euler_rates(self.angles_port.Eval(context), self.rates_port.Eval(context))
