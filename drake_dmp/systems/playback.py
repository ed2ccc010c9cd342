"""An open-loop DMP played back: its own fixed-step rollout as the ``dmp.pose`` source.

When nothing feeds back into a DMP (no phase stopping, no coupling acceleration, no moving goal)
its Diagram's discrete solution is a known function of time.  :func:`fixed_step_rollout` computes
it in numpy on the Diagram's step grid (the thesis's update 2.13/2.21/2.23, the same functions
``model.rollout(method="thesis")`` runs) for as long as the simulation lasts, and
:class:`DmpPlayback` outputs it as ``dmp.pose``, held over each step as the Diagram's discrete
state is: a controller sampling it at multiples of the step sees the Diagram's poses.

When only the position is fed back (an obstacle coupling into ``dmp.coupling_acceleration``) the
forcing and the orientation are still functions of time.  :class:`CoupledPositionDmp` steps the
position with the same thesis update as a discrete C++ ``AffineSystem`` fed the forcing's
precomputed values by a ``TrajectorySource`` and the coupling by its input, and plays the
orientation back (:class:`OrientationPlayback`): the DMP Diagram's poses, with one Python call
per step (the coupling input) instead of a Python forcing, canonical and transformation system.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import AffineSystem, Demultiplexer, Multiplexer, TrajectorySource
from pydrake.trajectories import DiscreteTimeTrajectory

from ..dmp.phase import tau_for
from ..dmp.rollout import ORIENTATION_ROLLOUTS, as_rotation
from ..dmp.trajectory import PoseTrajectory
from ..dmp.translation import Integration, forcing_drive, thesis_map, translation_rollout
from ..errors import ParameterError, field_error
from .collectable import Diagram, LeafSystem
from .open_loop import TIME_TOLERANCE
from .transformation import OptionalInput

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
        value.set_value(self._poses[step_index(context.get_time(), self._per_step, self._last)])


def step_index(t: float, per_step: float, last: int) -> int:
    """The fixed-step sample in force at time ``t``: ``floor(t / dt)``, at most ``last``."""
    return min(int(t * per_step + TIME_TOLERANCE), last)  # a step's time may round just below it


class OrientationPlayback(LeafSystem):
    """Input ``position`` (3); output ``dmp.pose``: that position with the orientation of sample
    ``floor(t / dt)`` of a fixed-step rollout's ``orientations`` (held over each step)."""

    def __init__(self, orientations, time_step: float):
        super().__init__()
        self._rotations = [RotationMatrix(np.asarray(R, dtype=float)) for R in orientations]
        self._last = len(self._rotations) - 1
        self._per_step = 1.0 / float(time_step)
        self.position_port = self.DeclareVectorInputPort("position", 3)
        self.DeclareAbstractOutputPort("dmp.pose", lambda: AbstractValue.Make(RigidTransform()), self._calc)
        self.set_name("orientation_playback")

    def _calc(self, context, value):
        R = self._rotations[step_index(context.get_time(), self._per_step, self._last)]
        value.set_value(RigidTransform(R, self.position_port.Eval(context)))


def thesis_position_system(p, tau: float, start, goal, time_step: float) -> AffineSystem:
    """The thesis step of translation part ``p`` (x, y, z) as a discrete ``AffineSystem``: state
    ``(y, v)`` from ``(start, 0)``, input ``(u_k, c_k)`` (the forcing's and a coupling's
    acceleration, 3 each), ``z_{k+1} = phi z_k + gain (u_k + c_k)`` on ``z = (y - g, v)``
    (:func:`~drake_dmp.dmp.translation.thesis_map`), output the state."""
    phi, gain = thesis_map(p, tau, time_step)
    eye, g = np.eye(3), np.asarray(goal, dtype=float)
    a = np.kron(phi, eye)
    b = np.kron(np.column_stack([gain, gain]), eye)
    f0 = np.concatenate([(1.0 - phi[0, 0]) * g, -phi[1, 0] * g])  # z = (y - g, v) in y
    system = AffineSystem(a, b, f0, np.eye(6), np.zeros((6, 6)), np.zeros(6), time_step)
    system.configure_default_state(np.concatenate([np.asarray(start, dtype=float), np.zeros(3)]))
    return system


class CoupledPositionDmp(Diagram):
    """A pose DMP whose position alone is fed back, in C++ but for the coupling input (see the
    module doc): the same poses as the thesis-step ``DmpDiagram`` of ``model`` from ``start``
    to ``goal``.

    Ports: outputs ``dmp.pose``, ``dmp.position``, ``dmp.velocity``; input
    ``dmp.coupling_acceleration`` (3 [m/s^2], held over each step; unconnected: zero).
    ``time_step`` is the step; the forcing and orientation are tabulated up to ``end_time`` [s]:
    the orientation's last sample holds after it, the forcing table ends there (a run beyond it
    raises from its ``DiscreteTimeTrajectory``).
    """

    def __init__(self, model, start, goal, start_orientation, goal_orientation, time_step: float,
                 end_time: float, name: str = "dmp"):
        super().__init__()
        if not playable(model):
            raise field_error(ParameterError, "model", model.translation and model.translation.columns,
                              "needs an x, y, z translation and an orientation part")
        self.time_step = dt = float(time_step)
        p, tau = model.translation, tau_for(model.duration, model.phase_horizon)
        y0, g = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
        t = dt * np.arange(math.ceil(end_time / dt - 1e-9) + 2)
        b = DiagramBuilder()
        forcing = b.AddSystem(TrajectorySource(DiscreteTimeTrajectory(
            list(t), list(forcing_drive(p, t, tau, p.scaling_terms(y0, g))[:, :, None]), TIME_TOLERANCE * dt)))
        forcing.set_name("translation.forcing")
        coupling = b.AddSystem(OptionalInput(3))
        coupling.set_name("translation.coupling")
        inputs = b.AddSystem(Multiplexer([3, 3]))
        inputs.set_name("translation.inputs")
        position = b.AddSystem(thesis_position_system(p, tau, y0, g, dt))
        position.set_name("translation.transformation")
        state = b.AddSystem(Demultiplexer([3, 3]))
        state.set_name("translation.state")
        rotations = fixed_step_rollout(model, y0, g, start_orientation, goal_orientation, dt, end_time).orientations
        pose = b.AddSystem(OrientationPlayback(rotations, dt))
        b.Connect(forcing.get_output_port(), inputs.get_input_port(0))
        b.Connect(coupling.output_port, inputs.get_input_port(1))
        b.Connect(inputs.get_output_port(), position.get_input_port())
        b.Connect(position.get_output_port(), state.get_input_port())
        b.Connect(state.get_output_port(0), pose.position_port)
        b.ExportInput(coupling.input_port, "dmp.coupling_acceleration")
        b.ExportOutput(pose.get_output_port(0), "dmp.pose")
        b.ExportOutput(state.get_output_port(0), "dmp.position")
        b.ExportOutput(state.get_output_port(1), "dmp.velocity")
        b.BuildInto(self)
        self.set_name(name)


__all__ = ["CoupledPositionDmp", "DmpPlayback", "OrientationPlayback", "fixed_step_rollout", "playable",
           "thesis_position_system"]
