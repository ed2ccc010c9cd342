"""The exact step of a DMP with no input connected: one C++ AffineSystem for all its linear parts.

With no goal input, no phase stopping and no coupling acceleration the forcing across step ``k``
is a function of ``k`` alone.  :func:`open_loop_diagram` tabulates it once per linear part
(:func:`.exact.step_forcing`: the translation and a ``log_quaternion`` orientation's ``y =
-gamma``), stacks the parts' exact step maps (:func:`.exact.transformation_matrices`)
block-diagonally into one discrete ``AffineSystem`` and feeds it from one ``TrajectorySource`` of
a ``DiscreteTimeTrajectory`` of those values at the steps' times (read only there; cheaper to
build and to read than a table of the step index or a piecewise polynomial); one
``VectorLogSink`` samples the state.  The acceleration (:func:`.exact.acceleration_matrices`), the phase (2.5) and
the orientation (:func:`drake_dmp.dmp.orientation_log.log_motion`) are derived from the samples
after the run, with the formulas the :class:`~drake_dmp.systems.builder.DmpDiagram`'s systems
evaluate.  :func:`drake_dmp.systems.simulate.simulate_dmp` runs it for ``integrator="exact"``
when :func:`covers` says so.
"""

from __future__ import annotations

import dataclasses as dc
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import AffineSystem, LogVectorOutput, TrajectorySource
from pydrake.trajectories import DiscreteTimeTrajectory

from ..dmp.model import Trajectory
from ..dmp.orientation_log import log_motion
from ..dmp.phase import phase, tau_for
from . import exact
from .builder import DmpDiagramOptions, log_part_state, orientation_ends, part_state
from .common import run_and_read_log

#: How near (in steps) the Simulator's update times must come to ``k dt`` to read step ``k``'s forcing.
TIME_TOLERANCE = 1e-6


def covers(model, build_options: dict) -> bool:
    """Whether the model and options need no input: translation and/or a ``log_quaternion``
    orientation, no goal input and no phase stopping."""
    kind = None if model.orientation is None else model.orientation.kind
    return kind in (None, "log_quaternion") and not build_options.get("goal_port") \
        and not build_options.get("phase_stop_gain")


@dc.dataclass(frozen=True)
class _Part:
    """One linear part: its name, DMP (gains, basis), start, goal, start velocity and the slice of
    the stacked state it occupies."""

    prefix: str
    dmp: object
    state: tuple
    offset: int


@dc.dataclass
class OpenLoopRun:
    """A built open-loop Diagram, its ``Simulator`` and what is needed to read it back; :meth:`run`
    may be called again (each run starts from the default context)."""

    model: object
    parts: list
    forcing: list          # per part: (samples, 3D) forcing across each step
    goal_rotation: object  # of a log_quaternion orientation
    tau: float
    duration: float
    samples: int
    simulator: Simulator
    sink: object

    def run(self, stats: dict | None = None) -> Trajectory:
        """Simulate from the default context (time 0, the start) and sample the outputs."""
        start = time.perf_counter()
        t, data = run_and_read_log(self.simulator, self.sink, self.duration, self.samples)
        if stats is not None:
            stats.update(derivative_evaluations=0, steps=0, wall_time=time.perf_counter() - start,
                         discrete_updates=int(self.simulator.get_num_discrete_updates()))
        return self._trajectory(t, data)

    def _trajectory(self, t, data) -> Trajectory:
        model = self.model
        columns = () if model.translation is None else tuple(model.translation.columns)
        traj = Trajectory(t=t, position_columns=columns)
        for part, forcing in zip(self.parts, self.forcing):
            dim = part.state[0].size
            y, v = data[:, part.offset:part.offset + dim], data[:, part.offset + dim:part.offset + 2 * dim]
            if part.prefix == "translation":
                gains = part.dmp.gains
                dd, a0 = exact.acceleration_matrices(part.state[1], self.tau, gains.alpha_y_dot, gains.alpha_y, False)
                traj.positions, traj.velocities = y, v
                traj.accelerations = np.hstack([y, v, forcing[:len(t)]]) @ dd.T + a0
            else:
                traj.orientations, traj.angular_velocities = log_motion(self.goal_rotation, y, v)
        traj.phase = phase(t, self.tau, self.parts[0].dmp.gains.alpha_x)
        return traj


def _parts(model, o: DmpDiagramOptions):
    """The linear parts of ``model`` from the options' start and goal, and the goal rotation."""
    parts, offset, goal_rotation = [], 0, None
    if model.translation is not None:
        state = part_state("translation", model.translation, o.start, o.goal, o.start_velocity)
        parts.append(_Part("translation", model.translation, state, offset))
        offset += 2 * state[0].size
    if model.orientation is not None:
        r0, goal_rotation = orientation_ends(model.orientation, o.start_orientation, o.goal_orientation)
        dmp = model.orientation.log_view()
        state = part_state("orientation.log", dmp, *log_part_state(model.orientation, r0, goal_rotation,
                                                                    o.start_angular_velocity))
        parts.append(_Part("orientation.log", dmp, state, offset))
    return parts, goal_rotation


def open_loop_diagram(model, duration: float, samples: int, options: DmpDiagramOptions) -> OpenLoopRun:
    """The open-loop exact step of ``model`` over ``samples`` steps of ``duration / (samples - 1)``,
    built and initialised (see the module doc); ``options`` as for the builder."""
    dt = duration / (samples - 1)
    tau = tau_for(duration, model.phase_horizon)
    parts, goal_rotation = _parts(model, options)
    forcing, blocks = [], []
    for part in parts:
        y0, g, _ = part.state
        gains = part.dmp.gains
        forcing.append(exact.step_forcing(part.dmp, part.dmp.scaling_terms(y0, g), tau, dt, samples))
        blocks.append(exact.transformation_matrices(y0.size, g, tau, gains.alpha_y_dot, gains.alpha_y, dt, False))
    a = _block_diagonal([b[0] for b in blocks])
    b = _block_diagonal([b[1] for b in blocks])
    f0 = np.concatenate([b[2] for b in blocks])
    n = a.shape[0]
    builder = DiagramBuilder()
    values = np.hstack(forcing)[:, :, None]  # sample k: the inputs of the step starting at k dt
    table = builder.AddSystem(TrajectorySource(DiscreteTimeTrajectory(list(dt * np.arange(samples)), list(values),
                                                                      TIME_TOLERANCE * dt)))
    table.set_name("forcing")
    linear = builder.AddSystem(AffineSystem(a, b, f0, np.eye(n), np.zeros((n, b.shape[1])), np.zeros(n), dt))
    linear.set_name("transformation")
    linear.configure_default_state(np.concatenate([np.concatenate(p.state[::2]) for p in parts]))
    builder.Connect(table.get_output_port(), linear.get_input_port())
    sink = LogVectorOutput(linear.get_output_port(), builder, dt)
    sink.set_name("log[state]")
    root = builder.Build()
    root.set_name(options.name)
    return OpenLoopRun(model, parts, forcing, goal_rotation, tau, duration, samples, Simulator(root), sink)


def _block_diagonal(blocks: list) -> np.ndarray:
    out = np.zeros((sum(m.shape[0] for m in blocks), sum(m.shape[1] for m in blocks)))
    r = c = 0
    for m in blocks:
        out[r:r + m.shape[0], c:c + m.shape[1]] = m
        r, c = r + m.shape[0], c + m.shape[1]
    return out
