"""Small Drake systems the tasks wire around the station: pose sources, arm control, pushes.

* :class:`PoseSource` - a commanded endpoint pose ``X_WE(t)`` from samples (the operator's
  signal or a numpy DMP rollout), linear in position and slerp in rotation, held after the end;
* :class:`GripperSchedule` - a piecewise-constant jaw-gap command;
* :class:`ArmDiffIK` - differential IK of one arm (damped least squares on the endpoint's
  spatial Jacobian, joint velocity and position limits enforced, commanded joints integrated as
  in Drake's ``DifferentialInverseKinematicsIntegrator``), producing the desired state of every
  actuated joint of the robot (the other arm and the head held, the fingers from the gripper
  command) for the plant's PD actuators;
* :class:`Shove` - an external force on one body during a time window
  (``ExternallyAppliedSpatialForce``), the "push the arm mid-task" disturbance of issue 4 item 4.

This is the task layer's minimal stand-in for the station's controller, used until the
station's own builder is available (see ``rig.py``).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.trajectories import PiecewisePose


class PoseSource(LeafSystem):
    """Output ``X_WE`` (RigidTransform) interpolating ``(t, p, R)`` samples; held outside them."""

    def __init__(self, t, p, R, t0: float = 0.0):
        super().__init__()
        t = np.asarray(t, dtype=float)
        poses = [RigidTransform(RotationMatrix(np.asarray(r)), np.asarray(x)) for x, r in zip(p, R)]
        self._traj = PiecewisePose.MakeLinear(list(t + t0), poses)
        self._t0, self._t1 = float(t[0] + t0), float(t[-1] + t0)
        self.DeclareAbstractOutputPort("X_WE", lambda: AbstractValue.Make(RigidTransform()), self._calc)
        self.set_name("pose_source")

    @property
    def end_time(self) -> float:
        return self._t1

    def _calc(self, context, value):
        t = min(max(context.get_time(), self._t0), self._t1)
        value.set_value(self._traj.GetPose(t))


class GripperSchedule(LeafSystem):
    """Output ``width`` (1): ``widths[k]`` from ``times[k]`` on."""

    def __init__(self, times, widths):
        super().__init__()
        self._times = np.asarray(times, dtype=float)
        self._widths = np.asarray(widths, dtype=float)
        self.DeclareVectorOutputPort("width", 1, self._calc)
        self.set_name("gripper_schedule")

    def _calc(self, context, out):
        k = max(int(np.searchsorted(self._times, context.get_time(), side="right")) - 1, 0)
        out.SetAtIndex(0, float(self._widths[k]))


class ArmDiffIK(LeafSystem):
    """Differential IK of arm ``side``: inputs ``X_WE_desired``, ``gripper_width``; output ``desired_state``.

    Discrete state: the 7 commanded arm angles, updated every ``period`` by
    ``q <- q + period * qdot`` with ``qdot`` the damped least-squares solution of
    ``J(q) qdot = K * err(X_WE(q), X_WE_desired)``, scaled down to the joint velocity limits and
    clipped to the position limits.  Commands come from the commanded (not measured) angles,
    which keeps diff IK free of contact jitter, like Drake's integrator.
    """

    def __init__(self, plant, baxter, side: str, q_initial: dict[str, np.ndarray], period: float = 0.01,
                 gain: float = 20.0, damping: float = 1e-3, velocity_scale: float = 0.5,
                 max_speed: float = 0.6, max_angular_speed: float = 1.5, posture=None,
                 posture_gain: float = 2.0):
        super().__init__()
        self._plant = plant
        self._ctx = plant.CreateDefaultContext()
        self._baxter = baxter
        self._side = side
        self._frame = baxter.gripper_frame(side)
        self._world = plant.world_frame()
        self._q_index = baxter.arm_position_indices(side)
        self._v_index = baxter.arm_velocity_indices(side)
        self._lower, self._upper = baxter.position_limits(side)
        self._vmax = velocity_scale * baxter.velocity_limits(side)
        self._period, self._gain, self._damping = period, gain, damping
        self._max_speed, self._max_w = max_speed, max_angular_speed
        self._posture = None if posture is None else np.asarray(posture, dtype=float)
        self._posture_gain = posture_gain
        # the actuated joints of the robot, in actuator order (the PD controllers' desired state)
        self._act_joints = [plant.get_joint_actuator(i).joint()
                            for i in plant.GetJointActuatorIndices(baxter.model_instance)]
        self._q_fixed = np.zeros(len(self._act_joints))
        for k, j in enumerate(self._act_joints):
            for s, q in q_initial.items():
                names = baxter.arm_joint_names[s]
                if j.name() in names:
                    self._q_fixed[k] = q[names.index(j.name())]
        self._arm_slots = [k for k, j in enumerate(self._act_joints) if j.name() in baxter.arm_joint_names[side]]
        self._finger_slot = [k for k, j in enumerate(self._act_joints)
                             if j.name() == baxter.finger_joint_names[side][0]]
        self.X_port = self.DeclareAbstractInputPort("X_WE_desired", AbstractValue.Make(RigidTransform()))
        self.gripper_port = self.DeclareVectorInputPort("gripper_width", 1)
        self._q_state = self.DeclareDiscreteState(np.asarray(q_initial[side], dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("desired_state", BasicVector(2 * len(self._act_joints)), self._calc,
                                     prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort("q_commanded", 7, lambda c, o: o.SetFromVector(c.get_discrete_state(0).value()),
                                     prerequisites_of_calc={self.xd_ticket()})
        self.set_name(f"{side}_diff_ik")

    def endpoint_pose(self, q_arm) -> RigidTransform:
        q = self._plant.GetPositions(self._ctx)
        q[self._q_index] = q_arm
        self._plant.SetPositions(self._ctx, q)
        return self._plant.CalcRelativeTransform(self._ctx, self._world, self._frame)

    def step(self, q_arm, X_desired: RigidTransform, dt: float) -> np.ndarray:
        """One diff-IK step from ``q_arm`` toward ``X_desired`` (pure, also used by the IK solve)."""
        X = self.endpoint_pose(q_arm)
        err_p = X_desired.translation() - X.translation()
        err_w = (X_desired.rotation() @ X.rotation().inverse()).ToAngleAxis()
        err_w = err_w.axis() * err_w.angle()
        v = self._gain * err_p
        w = self._gain * err_w
        n = np.linalg.norm(v)
        if n > self._max_speed:
            v *= self._max_speed / n
        n = np.linalg.norm(w)
        if n > self._max_w:
            w *= self._max_w / n
        J = self._plant.CalcJacobianSpatialVelocity(self._ctx, JacobianWrtVariable.kQDot, self._frame,
                                                    np.zeros(3), self._world, self._world)[:, self._q_index]
        V = np.concatenate([w, v])
        J_pinv = J.T @ np.linalg.inv(J @ J.T + self._damping * np.eye(6))
        qdot = J_pinv @ V
        if self._posture is not None:
            # secondary task in the null space: keep the elbow out, away from the torso
            qdot += (np.eye(7) - J_pinv @ J) @ (self._posture_gain * (self._posture - q_arm))
        scale = np.max(np.abs(qdot) / self._vmax)
        if scale > 1.0:
            qdot /= scale
        return np.clip(q_arm + dt * qdot, self._lower, self._upper)

    def _update(self, context, state):
        q = context.get_discrete_state(0).value().copy()
        state.get_mutable_vector(0).SetFromVector(self.step(q, self.X_port.Eval(context), self._period))

    def _calc(self, context, out):
        q = self._q_fixed.copy()
        q[self._arm_slots] = context.get_discrete_state(0).value()
        if self._finger_slot and self.gripper_port.HasValue(context):
            gap = float(self.gripper_port.Eval(context)[0])
            closed, opened = self._baxter.jaw_gap_range(self._side)
            q[self._finger_slot[0]] = self._baxter.finger_position_for_gap(self._side, min(max(gap, closed), opened))
        out.SetFromVector(np.concatenate([q, np.zeros_like(q)]))


class Shove(LeafSystem):
    """Output the list of ``ExternallyAppliedSpatialForce``: ``force_W`` on ``body`` during ``[t0, t1)``."""

    def __init__(self, body, force_W, t0: float, t1: float):
        super().__init__()
        self._body_index = body.index()
        self._f = np.asarray(force_W, dtype=float)
        self._t0, self._t1 = float(t0), float(t1)
        self.DeclareAbstractOutputPort("forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
                                       self._calc)
        self.set_name("shove")

    def _calc(self, context, value):
        f = ExternallyAppliedSpatialForce()
        f.body_index = self._body_index
        f.p_BoBq_B = np.zeros(3)
        on = self._t0 <= context.get_time() < self._t1
        f.F_Bq_W = SpatialForce(np.zeros(3), self._f if on else np.zeros(3))
        value.set_value([f])


class TrackingError(LeafSystem):
    """Output ``error`` (3): measured endpoint position minus the commanded ``X_WE_desired``.

    Feeds ``dmp.coupling``: the phase stopping of Ijspeert et al. (2013, eq. 17) slows the
    canonical system while the arm lags the DMP (pushed or blocked).
    """

    def __init__(self, plant, baxter, side: str):
        super().__init__()
        self._plant = plant
        self._ctx = plant.CreateDefaultContext()
        self._frame = baxter.gripper_frame(side)
        self._n = plant.num_positions(baxter.model_instance)
        self._instance = baxter.model_instance
        self.state_port = self.DeclareVectorInputPort("robot_state", plant.num_multibody_states(baxter.model_instance))
        self.X_port = self.DeclareAbstractInputPort("X_WE_desired", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("error", 3, self._calc)
        self.set_name("tracking_error")

    def _calc(self, context, out):
        x = self.state_port.Eval(context)
        self._plant.SetPositions(self._ctx, self._instance, x[: self._n])
        p = self._plant.CalcRelativeTransform(self._ctx, self._plant.world_frame(), self._frame).translation()
        out.SetFromVector(p - self.X_port.Eval(context).translation())
