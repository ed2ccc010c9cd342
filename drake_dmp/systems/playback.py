"""An open-loop DMP played back: its own fixed-step rollout as the ``dmp.pose`` source.

When nothing feeds back into a DMP (no phase stopping, no coupling acceleration, no moving goal)
its Diagram's discrete solution is a known function of time.  :func:`fixed_step_rollout` computes
it in numpy on the Diagram's step grid (the thesis's update 2.13/2.21/2.23, the same functions
``model.rollout(method="thesis")`` runs) for as long as the simulation lasts, and
:class:`DmpPlayback` outputs it as ``dmp.pose``, held over each step as the Diagram's discrete
state is: a controller sampling it at multiples of the step sees the Diagram's poses.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix

from ..dmp.phase import tau_for
from ..dmp.rollout import ORIENTATION_ROLLOUTS, as_rotation
from ..dmp.trajectory import PoseTrajectory
from ..dmp.translation import Integration, translation_rollout
from ..errors import ParameterError, field_error
from .collectable import LeafSystem

THESIS = Integration("thesis")


def playable(model) -> bool:
    """Whether :func:`fixed_step_rollout` covers ``model``: an ``x, y, z`` translation and an orientation."""
    p, o = model.translation, model.orientation
    return p is not None and tuple(p.columns) == ("x", "y", "z") and o is not None and o.kind in ORIENTATION_ROLLOUTS


def fixed_step_rollout(model, start, goal, start_orientation, goal_orientation, time_step: float,
                       end_time: float) -> PoseTrajectory:
    """The thesis's fixed-step solution at ``0, dt, 2 dt, ...`` up to at least ``end_time`` [s].

    ``tau`` is the model's (its demonstrated duration); past the duration the DMP keeps converging
    to its goal as the Diagram does.  Orientations are 3x3 matrices or ``(w, x, y, z)``.
    """
    if not playable(model):
        raise field_error(ParameterError, "model", model.translation and model.translation.columns,
                          "playback needs an x, y, z translation and an orientation part")
    dt = float(time_step)
    if not (math.isfinite(dt) and dt > 0.0 and end_time >= 0.0):
        raise field_error(ParameterError, "time_step", time_step, "must be a positive step")
    t = dt * np.arange(math.ceil(end_time / dt - 1e-9) + 1)
    p, o = model.translation, model.orientation
    tau = tau_for(model.duration, model.phase_horizon)
    y0, g = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    y, v, _ = translation_rollout(p, t, tau, (y0, g, np.zeros(3)), p.scaling_terms(y0, g), THESIS)
    r0, rg = as_rotation(start_orientation, "start_orientation"), as_rotation(goal_orientation, "goal_orientation")
    R, w = ORIENTATION_ROLLOUTS[o.kind](o, t, tau, (r0, rg, np.zeros(3)), THESIS)
    return PoseTrajectory(t, y, R, velocities=v, angular_velocities=w, position_columns=("x", "y", "z"),
                          name="dmp")


class DmpPlayback(LeafSystem):
    """Output ``dmp.pose`` (RigidTransform): sample ``floor(t / dt)`` of a fixed-step rollout, the
    last one after its end.  Named ``dmp`` like the Diagram it stands for; ``time_step`` is ``dt``."""

    def __init__(self, trajectory: PoseTrajectory, time_step: float, name: str = "dmp"):
        super().__init__()
        self.time_step = float(time_step)
        self.trajectory = trajectory
        self._poses = [RigidTransform(RotationMatrix(R), p)
                       for p, R in zip(trajectory.positions, trajectory.orientations)]
        self._last = len(self._poses) - 1
        self._per_step = 1.0 / self.time_step
        self.DeclareAbstractOutputPort("dmp.pose", lambda: AbstractValue.Make(RigidTransform()), self._calc)
        self.set_name(name)

    @property
    def end_time(self) -> float:
        return float(self.trajectory.t[-1])

    def _calc(self, context, value):
        k = int(context.get_time() * self._per_step + 1e-6)  # a step's time may round just below it
        value.set_value(self._poses[min(k, self._last)])


__all__ = ["DmpPlayback", "fixed_step_rollout", "playable"]
