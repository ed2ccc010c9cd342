"""Small Drake systems the tasks wire around the station: pose sources, arm control, pushes.

* :class:`PoseSource` - a commanded endpoint pose ``X_WE(t)`` from samples (the operator's
  signal or a numpy DMP rollout), linear in position and slerp in rotation, held after the end;
* :class:`CoupledPoseSource` - the same samples of planned segment DMPs, plus their response to
  a coupling acceleration (an obstacle coupling into the sequenced segments);
* :class:`GripperSchedule` - a piecewise-constant jaw-gap command;
* :class:`TrackingError` - measured minus commanded endpoint position, for phase stopping;
* :class:`Shove` - an external force on one body during a time window
  (``ExternallyAppliedSpatialForce``), the "push the arm mid-task" disturbance.
"""

from __future__ import annotations

import bisect

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import BasicVector
from pydrake.trajectories import PiecewisePolynomial, PiecewisePose

from ..dmp.derivatives import time_derivatives
from ..systems.collectable import LeafSystem


class PoseSource(LeafSystem):
    """Output ``X_WE`` (RigidTransform) interpolating ``(t, p, R)`` samples; held outside them."""

    def __init__(self, t, p, R, t0: float = 0.0):
        super().__init__()
        t = np.asarray(t, dtype=float)
        poses = [RigidTransform(RotationMatrix(np.asarray(r)), np.asarray(x)) for x, r in zip(p, R)]
        self.positions = np.asarray(p, dtype=float)  # (T, 3) the planned positions, to draw them
        self._traj = PiecewisePose.MakeLinear(list(t + t0), poses)
        self._t0, self._t1 = float(t[0] + t0), float(t[-1] + t0)
        self.DeclareAbstractOutputPort("X_WE", lambda: AbstractValue.Make(RigidTransform()), self._calc)
        self.set_name("pose_source")

    @property
    def end_time(self) -> float:
        return self._t1

    def _time(self, context) -> float:
        """The sample time in force: the context's, held at the ends."""
        return min(max(context.get_time(), self._t0), self._t1)

    def _calc(self, context, value):
        value.set_value(self._traj.GetPose(self._time(context)))


class CoupledPoseSource(PoseSource):
    """A :class:`PoseSource` of planned segment DMPs that also takes a coupling acceleration.

    The segment DMPs are linear in ``(y, v)`` and their forcing depends on the phase alone, so a
    coupled segment is its plan plus the transformation system's response to the coupling: the
    offset ``z = (y - y_plan, v - v_plan)`` steps every ``time_step`` as ``z_{k+1} = Ad z_k + Bc
    c_k`` (the exact step with ``c`` held, :func:`~drake_dmp.systems.exact.step_matrices`) with
    the ``tau`` and gains of the segment under way.  The offset carries across the joins (the
    next segment starts where the coupled one is) and its spring pulls it back to the plan.

    ``parts`` is ``[(t_start, translation part, tau)]`` per segment (``plan_sequence(...,
    with_parts=True)``).  Input ``dmp.coupling_acceleration`` (3 [m/s^2], unconnected: zero);
    outputs ``X_WE`` (the plan's orientation) and ``dmp.velocity`` (3).
    """

    def __init__(self, t, p, R, parts, time_step: float, t0: float = 0.0):
        super().__init__(t, p, R, t0)
        from ..systems.exact import step_matrices  # scipy.linalg, only when a coupled plan is built

        t = np.asarray(t, dtype=float) + t0
        self._starts = [float(s) + t0 for s, _, _ in parts]
        steps = [step_matrices(float(tau), part.gains.alpha_y_dot, part.gains.alpha_y, float(time_step))
                 for _, part, tau in parts]
        self._maps = [(ad, bc[:, 0]) for ad, _, _, bc in steps]
        self._velocity = PiecewisePolynomial.FirstOrderHold(t, time_derivatives(t, self.positions)[0].T)
        self._offset = self.DeclareDiscreteState(6)  # (dy, dv), 3 each
        self._coupling = self.DeclareVectorInputPort("dmp.coupling_acceleration", 3)
        self.DeclarePeriodicDiscreteUpdateEvent(float(time_step), 0.0, self._step)
        self.DeclareVectorOutputPort("dmp.velocity", 3, self._calc_velocity)
        self.set_name("coupled_pose_source")

    def _step(self, context, state):
        if not self._coupling.HasValue(context):
            return
        ad, bc = self._maps[max(bisect.bisect_right(self._starts, context.get_time()) - 1, 0)]
        z = ad @ self._offset_of(context) + np.outer(bc, self._coupling.Eval(context))
        state.get_mutable_vector(self._offset).SetFromVector(z.ravel())

    def _offset_of(self, context) -> np.ndarray:
        return np.asarray(context.get_discrete_state(self._offset).get_value()).reshape(2, 3)

    def _calc(self, context, value):
        X = self._traj.GetPose(self._time(context))
        X.set_translation(X.translation() + self._offset_of(context)[0])
        value.set_value(X)

    def _calc_velocity(self, context, out: BasicVector):
        out.SetFromVector(self._velocity.value(self._time(context))[:, 0] + self._offset_of(context)[1])


class GripperSchedule(LeafSystem):
    """Output ``width`` (1): ``widths[k]`` from ``times[k]`` on."""

    def __init__(self, times, widths):
        super().__init__()
        self._times = [float(t) for t in np.asarray(times, dtype=float)]
        self._widths = [float(w) for w in np.asarray(widths, dtype=float)]
        self.DeclareVectorOutputPort("width", 1, self._calc)
        self.set_name("gripper_schedule")

    def _calc(self, context, out):
        k = max(bisect.bisect_right(self._times, context.get_time()) - 1, 0)
        out.SetAtIndex(0, self._widths[k])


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
    """Output ``error`` (3): measured endpoint position minus the commanded one.

    Feeds ``dmp.coupling``: the phase stopping of Ijspeert et al. (2013, eq. 17) slows the
    canonical system while the arm lags the DMP (pushed or blocked).
    """

    def __init__(self):
        super().__init__()
        self.measured_port = self.DeclareAbstractInputPort("X_WE", AbstractValue.Make(RigidTransform()))
        self.desired_port = self.DeclareAbstractInputPort("X_WE_desired", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("error", 3, self._calc)
        self.set_name("tracking_error")

    def _calc(self, context, out):
        out.SetFromVector(self.measured_port.Eval(context).translation()
                          - self.desired_port.Eval(context).translation())
