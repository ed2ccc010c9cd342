"""Baxter's control: differential IK per active arm, joint PD actuators, gripper, reachability flag.

Data path of one arm (``side``)::

    X_WE_desired ─▶ PoseHold ─▶ DifferentialInverseKinematicsIntegrator ─▶ q_cmd ─┐
                          └──────────────▶ ReachabilityMonitor ◀──────────────────┤
    gripper_width ─────────────────────────────▶ BaxterCommand (all 19 q) ◀───────┘
                       ─▶ StateInterpolatorWithDiscreteDerivative ─▶ [q_d, v_d] ─▶ plant desired state

* Diff IK runs on a *controller plant* of Baxter alone, with explicit limits: the active arm's
  joints get the model's limits (velocities scaled by ``control.velocity_limit_scale``), every
  other joint zero velocity, so it is held.  It integrates its own command (open loop, drake#9773).
* Joints follow the desired state through the plant's PD actuators (implicit in SAP).  Gravity
  is off for Baxter's bodies, as the real robot compensates it (decisions: "No gravity on
  Baxter's links").
* The gripper command is the inner jaw gap [m], clipped to the hand's range (logged once per
  hand); each pad squeezes with at most ``control.gripper_force_limit``.
"""

from __future__ import annotations

import logging
import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsIntegrator,
    DifferentialInverseKinematicsParameters,
)
from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant
from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains
from pydrake.systems.framework import BasicVector

from ..errors import ParameterError, field_error
from ..systems.collectable import LeafSystem
from .baxter import HEAD_JOINT, BaxterInstance, add_baxter
from .facts import SIDES

log = logging.getLogger(__name__)


def make_controller_plant(scenario) -> tuple[MultibodyPlant, BaxterInstance]:
    """Baxter alone, welded like the station's, for kinematics (diff IK, FK of commands)."""
    plant = MultibodyPlant(time_step=scenario.plant.time_step)
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)  # finger coupler
    baxter = add_baxter(plant, X_WB=RigidTransform([0, 0, scenario.baxter.base_height]))
    plant.Finalize()
    plant.set_name("baxter.controller_plant")
    return plant, baxter


def initial_arm_positions(scenario, baxter: BaxterInstance) -> dict[str, np.ndarray]:
    """Initial 7 angles per arm: the explicit ``baxter.<side>_q`` or the named pose."""
    b = scenario.baxter
    q = baxter.named_poses[b.initial_pose]
    return {side: np.asarray(getattr(b, f"{side}_q") if getattr(b, f"{side}_q") is not None else q[side],
                             dtype=float) for side in SIDES}


def initial_gripper_width(scenario, baxter: BaxterInstance, side: str) -> float:
    closed, opened = baxter.jaw_gap_range(side)
    w = scenario.baxter.initial_gripper_width
    return opened if w is None else float(np.clip(w, closed, opened))


def full_positions(ctrl_baxter: BaxterInstance, arms: dict[str, np.ndarray], widths: dict[str, float]) -> np.ndarray:
    """Baxter's full position vector (controller-plant order) from arm angles and jaw gaps (clipped)."""
    plant = ctrl_baxter.plant
    context = plant.CreateDefaultContext()
    for side in SIDES:
        ctrl_baxter.set_arm_positions(context, side, arms[side])
        closed, opened = ctrl_baxter.jaw_gap_range(side)  # clipped, like the gripper_width input
        q_f = ctrl_baxter.finger_position_for_gap(side, float(np.clip(widths[side], closed, opened)))
        lf, rf = ctrl_baxter.finger_joint_names[side]
        ctrl_baxter.joint(lf).set_translation(context, q_f)
        ctrl_baxter.joint(rf).set_translation(context, -q_f)
    ctrl_baxter.joint(HEAD_JOINT).set_angle(context, 0.0)
    return plant.GetPositions(context).copy()


def diff_ik_parameters(ctrl_plant: MultibodyPlant, baxter: BaxterInstance, side: str,
                       control, q0: np.ndarray) -> DifferentialInverseKinematicsParameters:
    """Diff IK parameters for one arm, with explicit position and velocity limits."""
    nq, nv = ctrl_plant.num_positions(), ctrl_plant.num_velocities()
    params = DifferentialInverseKinematicsParameters(nq, nv)
    nominal = np.array(q0, dtype=float)
    posture = getattr(control, f"{side}_posture")
    if posture is not None:  # the null-space target of joint centering
        nominal[baxter.arm_position_indices(side)] = posture
    params.set_nominal_joint_position(nominal)
    lower, upper = ctrl_plant.GetPositionLowerLimits(), ctrl_plant.GetPositionUpperLimits()
    # Joints other than this arm's are held: zero velocity, limits widened to include q0.
    v_max = np.zeros(nv)
    arm_v = baxter.arm_velocity_indices(side)
    v_max[arm_v] = control.velocity_limit_scale * ctrl_plant.GetVelocityUpperLimits()[arm_v]
    held = np.ones(nq, dtype=bool)
    held[baxter.arm_position_indices(side)] = False
    lower = np.where(held, np.minimum(lower, q0), lower)
    upper = np.where(held, np.maximum(upper, q0), upper)
    params.set_joint_position_limits((lower, upper))
    params.set_joint_velocity_limits((-v_max, v_max))
    v = control.max_endpoint_speed
    params.set_end_effector_translational_velocity_limits([-v, -v, -v], [v, v, v])
    params.set_end_effector_angular_speed_limit(control.max_endpoint_angular_speed)
    if control.joint_centering_gain > 0:  # only this arm's joints are pulled to the posture
        K = np.zeros((nv, nv))
        K[arm_v, arm_v] = control.joint_centering_gain
        params.set_joint_centering_gain(K)
    return params


def make_diff_ik(ctrl_plant: MultibodyPlant, baxter: BaxterInstance, side: str, scenario,
                 q0: np.ndarray) -> DifferentialInverseKinematicsIntegrator:
    params = diff_ik_parameters(ctrl_plant, baxter, side, scenario.control, q0)
    ik = DifferentialInverseKinematicsIntegrator(ctrl_plant, baxter.gripper_frame(side),
                                                 scenario.control.diff_ik_period, params)
    ik.set_name(f"baxter.{side}.diff_ik")
    return ik


class PoseHold(LeafSystem):
    """Passes a desired pose through; when its input is unconnected it holds a default pose.

    The default (a context parameter) is set by the station to the initial endpoint pose, so an arm
    whose target nobody drives stays where it started.
    """

    def __init__(self, X_default: RigidTransform):
        super().__init__()
        self._X = self.DeclareAbstractParameter(AbstractValue.Make(RigidTransform(X_default)))
        self._input = self.DeclareAbstractInputPort("X_WE_desired", AbstractValue.Make(RigidTransform()))
        self.DeclareAbstractOutputPort("X_WE", lambda: AbstractValue.Make(RigidTransform()), self._calc)

    def set_default_pose(self, context, X: RigidTransform) -> None:
        context.get_mutable_abstract_parameter(self._X).set_value(RigidTransform(X))

    def _calc(self, context, output):
        port = self._input
        X = port.Eval(context) if port.HasValue(context) else context.get_abstract_parameter(self._X).get_value()
        output.set_value(X)


class BaxterCommand(LeafSystem):
    """Assembles Baxter's full desired position vector from the arm IK commands and jaw gaps.

    Inputs ``<side>.q`` (full controller-plant q from that arm's diff IK; only its arm entries are
    used) for active arms, ``<side>.gripper_width`` (m, optional: unconnected = initial width).
    Output ``q_desired``: everything not commanded holds the initial value ``q0`` (a parameter).
    """

    def __init__(self, baxter: BaxterInstance, active_arms, q0: np.ndarray, widths: dict[str, float]):
        super().__init__()
        self._baxter = baxter
        self._active = tuple(active_arms)
        self._warned: set[str] = set()  # hands whose out-of-range width was reported
        nq = len(q0)
        self._q0 = self.DeclareNumericParameter(BasicVector(np.asarray(q0, dtype=float)))
        self._widths = self.DeclareNumericParameter(BasicVector([float(widths[s]) for s in SIDES]))
        self._arm_idx = {s: np.asarray(baxter.arm_position_indices(s)) for s in SIDES}
        self._ranges = {s: baxter.jaw_gap_range(s) for s in SIDES}
        self._finger_idx = {s: [baxter.joint(n).position_start() for n in baxter.finger_joint_names[s]]
                            for s in SIDES}
        self._q_ports = {s: self.DeclareVectorInputPort(f"{s}.q", nq) for s in self._active}
        self._w_ports = {s: self.DeclareVectorInputPort(f"{s}.gripper_width", 1) for s in SIDES}
        self.DeclareVectorOutputPort("q_desired", nq, self._calc)

    def set_defaults(self, context, q0: np.ndarray, widths: dict[str, float]) -> None:
        """Held positions and the widths used while a gripper input is unconnected."""
        context.get_mutable_numeric_parameter(self._q0).SetFromVector(q0)
        context.get_mutable_numeric_parameter(self._widths).SetFromVector([widths[s] for s in SIDES])

    def q_input(self, side: str):
        return self._q_ports[side]

    def width_input(self, side: str):
        return self._w_ports[side]

    def _calc(self, context, output):
        q = np.array(context.get_numeric_parameter(self._q0).get_value())
        for side in self._active:
            idx = self._arm_idx[side]
            q[idx] = self._q_ports[side].Eval(context)[idx]
        defaults = context.get_numeric_parameter(self._widths).get_value()
        for k, side in enumerate(SIDES):
            port = self._w_ports[side]
            width = float(port.Eval(context)[0]) if port.HasValue(context) else float(defaults[k])
            closed, opened = self._ranges[side]
            if not math.isfinite(width):
                raise field_error(ParameterError, f"baxter.{side}.gripper_width", width, "must be a finite width [m]")
            if not closed - 1e-9 <= width <= opened + 1e-9 and side not in self._warned:
                self._warned.add(side)
                log.warning("baxter.%s.gripper_width=%.4f m is outside the jaw range [%.4f, %.4f] m: clipped "
                            "(use Station.gripper_closed/gripper_open; warned once)", side, width, closed, opened)
            q_f = 0.5 * (min(max(width, closed), opened) - closed)
            lf, rf = self._finger_idx[side]
            q[lf], q[rf] = q_f, -q_f
        output.SetFromVector(q)


class EndpointPoses(LeafSystem):
    """Measured endpoint poses X_WE per side, by FK of the measured Baxter positions."""

    def __init__(self, ctrl_plant: MultibodyPlant, baxter: BaxterInstance):
        super().__init__()
        self._plant, self._baxter = ctrl_plant, baxter
        self._context = ctrl_plant.CreateDefaultContext()
        nx = ctrl_plant.num_positions() + ctrl_plant.num_velocities()
        self._state = self.DeclareVectorInputPort("baxter.state", nx)
        for side in SIDES:
            self.DeclareAbstractOutputPort(f"{side}.X_WE", lambda: AbstractValue.Make(RigidTransform()),
                                           lambda context, out, side=side: self._calc(context, out, side))

    def _calc(self, context, output, side):
        nq = self._plant.num_positions()
        self._plant.SetPositions(self._context, self._state.Eval(context)[:nq])
        output.set_value(self._baxter.gripper_frame(side).CalcPoseInWorld(self._context))


def configure_actuators(plant: MultibodyPlant, baxter: BaxterInstance, control) -> None:
    """PD gains on every Baxter actuator; gripper force limit; gravity off for Baxter.

    Gravity off stands for Baxter's own gravity compensation and shoulder springs (see the module
    docstring: with gravity on, s1 needs 50.2 N m in neutral, above its 50 N m limit).
    """
    finger_joints = {baxter.finger_joint_names[s][0] for s in SIDES}
    # GetJointActuatorIndices(instance) is empty before Finalize(), so walk all actuators.
    for i in range(plant.num_actuators()):
        actuator = plant.get_mutable_joint_actuator(JointActuatorIndex(i))
        if actuator.model_instance() != baxter.model_instance:
            continue
        if actuator.joint().name() in finger_joints:
            actuator.set_controller_gains(PdControllerGains(p=control.gripper_kp, d=control.gripper_kd))
            # One actuated finger drives the other through the coupler, so each pad presses with
            # half the actuator force: the limit is twice the per-pad squeezing force.
            actuator.set_effort_limit(2.0 * control.gripper_force_limit)
        else:
            actuator.set_controller_gains(PdControllerGains(p=control.arm_kp, d=control.arm_kd))
    plant.set_gravity_enabled(baxter.model_instance, False)


def desired_state_selector(plant: MultibodyPlant, baxter: BaxterInstance, ctrl_plant: MultibodyPlant) -> np.ndarray:
    """Matrix mapping Baxter's [q; v] to the desired-state port's [q_a; v_a] (actuator order).

    Baxter's [q; v] is in the controller plant's order (Baxter alone, so its indices are the
    instance's); the station plant's actuators are matched to it by joint name.
    """
    nq, nv = ctrl_plant.num_positions(), ctrl_plant.num_velocities()
    actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices(baxter.model_instance)]
    na = len(actuators)
    S = np.zeros((2 * na, nq + nv))
    for k, a in enumerate(actuators):
        joint = ctrl_plant.GetJointByName(a.joint().name())
        S[k, joint.position_start()] = 1.0
        S[na + k, nq + joint.velocity_start()] = 1.0
    return S
