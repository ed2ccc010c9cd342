"""The exact step of a DMP with no input connected: one C++ AffineSystem for all its linear parts.

With no goal input, no phase stopping and no coupling acceleration the forcing across step ``k``
is a function of ``k`` alone.  :func:`open_loop_diagram` tabulates it once per linear part
(:func:`.exact.step_forcing`: the translation and a ``log_quaternion`` orientation's ``y =
-gamma``), stacks the parts' exact step maps (:func:`.exact.transformation_matrices`)
block-diagonally into one discrete ``AffineSystem``, lifted to :data:`STEPS_PER_UPDATE` steps per
update (its state the last steps' states), fed by a ``TrajectorySource`` of a
``DiscreteTimeTrajectory`` (the values at the updates' times only); one ``VectorLogSink`` samples
the state.  The acceleration (:func:`.exact.acceleration_matrices`), the phase (2.5) and the
orientation (:func:`drake_dmp.dmp.orientation_log.log_motion`) are derived from the samples after
the run, with the formulas the :class:`~drake_dmp.systems.builder.DmpDiagram`'s systems evaluate.
:func:`drake_dmp.systems.simulate.simulate_dmp` runs it for ``integrator="exact"`` when
:func:`covers` says so.
"""

from __future__ import annotations

import dataclasses as dc
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import AffineSystem, TrajectorySource, VectorLogSink
from pydrake.trajectories import DiscreteTimeTrajectory

from ..dmp.model import Trajectory
from ..dmp.orientation_log import log_motion
from ..dmp.phase import phase, tau_for
from . import exact
from .builder import DmpDiagramOptions, log_part_state, orientation_ends, part_state
from .common import run_and_read_log

#: How near (in steps) the Simulator's update times must come to ``k dt`` to read step ``k``'s forcing.
TIME_TOLERANCE = 1e-6
#: Exact steps per discrete update (the lifted system of :func:`_lifted`): the Simulator's cost per
#: update hardly grows with the state's size, so a few steps at once cost about one (decisions:
#: "The open-loop exact step").
STEPS_PER_UPDATE = 5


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
    dt: float
    samples: int
    steps_per_update: int
    simulator: Simulator
    sink: object

    def run(self, stats: dict | None = None) -> Trajectory:
        """Simulate from the default context (time 0, the start) and sample the outputs."""
        start = time.perf_counter()
        m = self.steps_per_update
        updates = -(-(self.samples - 1) // m)
        _, data = run_and_read_log(self.simulator, self.sink, updates * m * self.dt, updates + 1)
        n = data.shape[1] // m
        # log j holds the states of steps jm - m + 1 ... jm; the first, only the start (its last block)
        states = np.vstack([data[0, -n:], data[1:].reshape(-1, n)])[:self.samples]
        if stats is not None:
            stats.update(derivative_evaluations=0, steps=0, wall_time=time.perf_counter() - start,
                         discrete_updates=int(self.simulator.get_num_discrete_updates()), steps_per_update=m)
        return self._trajectory(self.dt * np.arange(self.samples), states)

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
    blocks = [exact.transformation_matrices(p.state[0].size, p.state[1], tau, p.dmp.gains.alpha_y_dot,
                                            p.dmp.gains.alpha_y, dt, False) for p in parts]
    sizes = [b[1].shape[1] for b in blocks]
    m = STEPS_PER_UPDATE
    updates = -(-(samples - 1) // m)
    inputs = np.hstack([exact.step_forcing(p.dmp, p.dmp.scaling_terms(*p.state[:2]), tau, dt, (updates + 1) * m)
                        for p in parts])
    a, b, f0 = _lifted(_block_diagonal([b[0] for b in blocks]), _block_diagonal([b[1] for b in blocks]),
                       np.concatenate([b[2] for b in blocks]), m)
    n = a.shape[0]
    builder = DiagramBuilder()
    values = inputs.reshape(updates + 1, -1, 1)  # update j: the inputs of steps jm ... jm + m - 1
    table = _named("forcing", TrajectorySource(DiscreteTimeTrajectory(list(m * dt * np.arange(updates + 1)),
                                                                     list(values), TIME_TOLERANCE * dt)))
    linear = _named("transformation", AffineSystem(a, b, f0, np.eye(n), np.zeros((n, b.shape[1])), np.zeros(n),
                                                   m * dt))
    start = np.zeros(n)
    start[n - n // m:] = np.concatenate([np.concatenate(p.state[::2]) for p in parts])
    linear.configure_default_state(start)
    sink = _named("log[state]", VectorLogSink(n, m * dt))  # LogVectorOutput's sink
    for system in (table, linear, sink):
        builder.AddSystem(system)
    builder.Connect(table.get_output_port(), linear.get_input_port())
    builder.Connect(linear.get_output_port(), sink.get_input_port())
    root = builder.Build()
    root.set_name(options.name)
    return OpenLoopRun(model, parts, [f[:samples] for f in np.hsplit(inputs[:samples], np.cumsum(sizes)[:-1])],
                       goal_rotation, tau, dt, samples, m, Simulator(root), sink)


def _named(name: str, system):
    """``system`` named ``name``: named before it is added, as the builder would otherwise name it
    after its demangled C++ type (~50 us a system)."""
    system.set_name(name)
    return system


def _lifted(a: np.ndarray, b: np.ndarray, f0: np.ndarray, m: int):
    """``(A, B, f0)`` of ``m`` steps of ``z' = a z + b u + f0`` at once: state the last ``m`` states
    ``(z_{k-m+1}, ..., z_k)``, input ``(u_k, ..., u_{k+m-1})``, next state ``(z_{k+1}, ..., z_{k+m})``."""
    n, p = b.shape
    big_a, big_b, big_f = np.zeros((m * n, m * n)), np.zeros((m * n, m * p)), np.zeros(m * n)
    from_z, from_u, from_f = np.eye(n), np.zeros((n, m * p)), np.zeros(n)  # z_{k+i} in terms of z_k, u, f0
    for i in range(m):
        from_z, from_u, from_f = a @ from_z, a @ from_u, a @ from_f + f0
        from_u[:, i * p:(i + 1) * p] += b
        rows = slice(i * n, (i + 1) * n)
        big_a[rows, (m - 1) * n:], big_b[rows], big_f[rows] = from_z, from_u, from_f
    return big_a, big_b, big_f


def _block_diagonal(blocks: list) -> np.ndarray:
    out = np.zeros((sum(m.shape[0] for m in blocks), sum(m.shape[1] for m in blocks)))
    r = c = 0
    for m in blocks:
        out[r:r + m.shape[0], c:c + m.shape[1]] = m
        r, c = r + m.shape[0], c + m.shape[1]
    return out
