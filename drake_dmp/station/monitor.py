"""Per-arm status of Baxter's control: is the target reachable, is the arm blocked, how fast is it.

``ik_status`` (a vector output of :class:`ReachabilityMonitor`, exported as ``baxter.<side>.ik_status``):

=== ========================= ===============================================================
 #  name                      meaning
=== ========================= ===============================================================
 0  unreachable               1 while diff IK cannot bring its *command* to the target
 1  position_error            |p_target - p_command| [m] (FK of the diff-IK command)
 2  angle_error               angle of R_command^T R_target [rad]
 3  measured_position_error   |p_target - p_measured| [m] (the plant's endpoint)
 4  measured_angle_error      [rad]
 5  blocked                   1 while the measured endpoint stays away from the command
 6  diff_ik_status            0 solution found, 1 no solution, 2 stuck (Drake's status for the
                              command; evaluated only while the command is off target)
 7  velocity_ratio            max over the arm's joints of |v_measured| / the sheet's limit
=== ========================= ===============================================================

Criteria (tolerances in :class:`~drake_dmp.station.scenario.ControlConfig`):

* *unreachable*: the command is off target for ``unreachable_after`` seconds while Drake's
  ``DoDifferentialInverseKinematics`` reports "stuck"/"no solution", or while the error of a
  target that stayed put shrank by less than the fraction ``unreachable_progress`` (a stuck but
  creeping command is flagged, a long velocity-limited move is not);
* *blocked*: the measured endpoint stays away from the command's FK for ``unreachable_after``
  seconds (pressed against the table, a cube or itself);
* *velocity_ratio* > 1: the PD tracking drove a joint past its velocity limit (logged once).

Each flag change is logged (warning when raised).  The monitor updates every diff-IK period, or
every ``period`` seconds given (a multiple of it: the timers and the progress window count in
its own updates, so a flag is raised up to one ``period`` later).
"""

from __future__ import annotations

import logging
import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsStatus,
    DoDifferentialInverseKinematics,
)

from ..systems.collectable import LeafSystem

log = logging.getLogger(__name__)

IK_STATUS_FIELDS = ("unreachable", "position_error", "angle_error", "measured_position_error",
                    "measured_angle_error", "blocked", "diff_ik_status", "velocity_ratio")
_DIFF_IK_CODES = {DifferentialInverseKinematicsStatus.kSolutionFound: 0.0,
                  DifferentialInverseKinematicsStatus.kNoSolutionFound: 1.0,
                  DifferentialInverseKinematicsStatus.kStuck: 2.0}
# discrete state: the 8 outputs, then timers and the window of errors
_T_STUCK, _T_BLOCKED, _STATIC, _TARGET = 8, 9, 10, 11   # _TARGET: 12 entries of X_WE_desired (R, p)
_WINDOW = 23


def pose_errors(X_a: RigidTransform, X_b: RigidTransform) -> tuple[float, float]:
    """(|p_a - p_b| [m], angle of R_a^T R_b [rad]).

    The angle from the trace, cos = (tr(R_a^T R_b) - 1) / 2 (resolution ~1e-8 rad near 0, far
    below any tolerance here; cheaper than an angle-axis conversion at every diff-IK step).
    """
    return _pose_errors((X_a.rotation().matrix(), X_a.translation()), (X_b.rotation().matrix(), X_b.translation()))


def _pose_errors(a, b) -> tuple[float, float]:
    """:func:`pose_errors` of ``(R, p)`` pairs, in plain floats: the monitor calls it three times a step."""
    d = (a[1] - b[1]).tolist()
    c = 0.5 * (float(np.vdot(a[0], b[0])) - 1.0)
    return math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), math.acos(max(-1.0, min(1.0, c)))


class ReachabilityMonitor(LeafSystem):
    """Flags an unreachable target and a blocked arm; see the module docstring for ``ik_status``."""

    def __init__(self, ctrl_plant, baxter, side: str, control, params, period: float | None = None):
        """``params``: the diff IK parameters of the arm's integrator (``controllers.diff_ik_parameters``);
        ``period``: seconds between updates (default: ``control.diff_ik_period``)."""
        super().__init__()
        params.set_time_step(control.diff_ik_period)
        self._params = params
        self._plant, self._frame, self._side = ctrl_plant, baxter.gripper_frame(side), side
        self._context = ctrl_plant.CreateDefaultContext()
        self._tol_p, self._tol_a = control.unreachable_position_tol, np.radians(control.unreachable_angle_tol_deg)
        self._blk_p, self._blk_a = control.blocked_position_tol, np.radians(control.blocked_angle_tol_deg)
        self._after = control.unreachable_after
        self._period = float(control.diff_ik_period if period is None else period)
        self._progress = control.unreachable_progress
        self._n = max(2, round(self._after / self._period) + 1)
        self._v_idx = baxter.arm_velocity_indices(side)
        self._v_max = ctrl_plant.GetVelocityUpperLimits()[self._v_idx]
        self._nq = ctrl_plant.num_positions()
        self._speed_warned = False
        self._desired = self.DeclareAbstractInputPort("X_WE_desired", AbstractValue.Make(RigidTransform()))
        self._q = self.DeclareVectorInputPort("q_command", self._nq)
        self._measured = self.DeclareAbstractInputPort("X_WE_measured", AbstractValue.Make(RigidTransform()))
        self._state_in = self.DeclareVectorInputPort("baxter.state", self._nq + ctrl_plant.num_velocities())
        self._state = self.DeclareDiscreteState(_WINDOW + self._n)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
        self.DeclareVectorOutputPort("ik_status", len(IK_STATUS_FIELDS), self._output, {self.xd_ticket()})

    def errors(self, context) -> tuple[float, float]:
        """Target vs FK of the diff-IK command: (position [m], angle [rad])."""
        return pose_errors(self._desired.Eval(context), self._command_pose(context))

    def _command_pose(self, context) -> RigidTransform:
        """FK of the diff-IK command (left in ``self._context`` for the diff-IK status query)."""
        self._plant.SetPositions(self._context, self._q.Eval(context))
        return self._frame.CalcPoseInWorld(self._context)

    def _diff_ik_code(self, X_des: RigidTransform) -> float:
        result = DoDifferentialInverseKinematics(self._plant, self._context, X_des, self._frame, self._params)
        return _DIFF_IK_CODES.get(result.status, 1.0)

    def _update(self, context, discrete_state):
        x = np.array(context.get_discrete_state(0).get_value())
        X_des = self._desired.Eval(context)
        X_cmd, X_meas = self._command_pose(context), self._measured.Eval(context)
        des, cmd, meas = ((X.rotation().matrix(), X.translation()) for X in (X_des, X_cmd, X_meas))
        dp, da = _pose_errors(des, cmd)
        dpm, dam = _pose_errors(des, meas)
        far = dp > self._tol_p or da > self._tol_a
        code = self._diff_ik_code(X_des) if far else 0.0

        # the target's window: restart it whenever the target moves
        target = np.concatenate([des[0].ravel(), des[1]])
        moved = float(np.abs(target - x[_TARGET:_TARGET + 12]).max()) > 1e-9   # (np.allclose is slow here)
        static = 0.0 if moved else x[_STATIC] + 1
        # one error in metres (the angle weighted by the tolerances), appended to the window
        window = np.append(x[_WINDOW + 1:], dp + da * self._tol_p / self._tol_a)
        oldest = window[0]
        no_progress = static >= self._n - 1 and oldest - window[-1] < self._progress * oldest
        t_stuck = x[_T_STUCK] + self._period if far and code != 0.0 else 0.0
        flag = 1.0 if far and (t_stuck >= self._after - 1e-9 or no_progress) else 0.0

        dpb, dab = _pose_errors(cmd, meas)
        t_blocked = x[_T_BLOCKED] + self._period if dpb > self._blk_p or dab > self._blk_a else 0.0
        blocked = 1.0 if t_blocked >= self._after - 1e-9 else 0.0
        v = self._state_in.Eval(context)[self._nq:][self._v_idx]
        ratio = float(np.max(np.abs(v) / self._v_max))
        self._report(context.get_time(), x, flag, blocked, ratio, dp, da, dpb)
        out = [flag, dp, da, dpm, dam, blocked, code, ratio, t_stuck, t_blocked, static]
        discrete_state.get_mutable_vector(0).SetFromVector(np.concatenate([out, target, window]))

    def _report(self, t, x, flag, blocked, ratio, dp, da, dpb):
        side = self._side
        if flag and not x[0]:
            log.warning("baxter.%s: target unreachable at t=%.2f s (endpoint command %.1f mm / %.2f deg away)",
                        side, t, 1e3 * dp, np.degrees(da))
        elif x[0] and not flag:
            log.info("baxter.%s: target reachable again at t=%.2f s", side, t)
        if blocked and not x[5]:
            log.warning("baxter.%s: arm blocked at t=%.2f s (measured endpoint %.1f mm from its command)",
                        side, t, 1e3 * dpb)
        elif x[5] and not blocked:
            log.info("baxter.%s: arm free again at t=%.2f s", side, t)
        if ratio > 1.0 and not self._speed_warned:
            self._speed_warned = True
            log.warning("baxter.%s: a joint moved at %.2fx its velocity limit at t=%.2f s (PD tracking; "
                        "ik_status[7] reports the ratio; warned once)", side, ratio, t)

    def _output(self, context, output):
        output.SetFromVector(context.get_discrete_state(0).get_value()[:len(IK_STATUS_FIELDS)])
