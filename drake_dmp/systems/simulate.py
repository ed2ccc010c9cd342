"""Simulate a DMP Diagram with Drake's ``Simulator`` and sample it into a ``Trajectory``.

The integrator is chosen with :class:`pydrake.systems.analysis.SimulatorConfig` and
``ApplySimulatorConfig`` (pydrake binds only the RK2/RK3 integrators as classes; the config
reaches all of Drake's schemes by name):

* ``"runge_kutta3"`` (default): error-controlled third-order Runge-Kutta, ``accuracy`` settable
  (default :data:`ACCURACY`);
* any other Drake scheme name (``"runge_kutta5"``, ``"radau3"``, ``"implicit_euler"`` ...);
* ``"thesis"``: the Diagram is built in discrete mode with ``dt = duration / (samples - 1)``, so
  each periodic update is the thesis's semi-implicit Euler step 2.13 / 2.21 and the exponential
  map step 2.23; this equals ``model.rollout(method="thesis")``;
* ``"exact"``: discrete with the same ``dt``, each step the exact solution of the linear
  transformation system with the forcing held second-order, as ``model.rollout()`` steps it
  (:mod:`.exact`: translation and the ``log_quaternion`` / ``axes`` orientations, no
  ``dmp.temporal_scale`` input).

Outputs are sampled by one ``VectorLogSink`` publishing every ``dt`` (``samples`` points from 0 to
``duration`` inclusive); a ``log_quaternion`` orientation is sampled as its log state and mapped to
rotations and angular velocities after the run, in one vectorised call.
"""

from __future__ import annotations

import logging
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, Multiplexer

from ..dmp.dynamics import check_thesis_samples
from ..dmp.model import Trajectory
from ..dmp.phase import tau_for
from ..errors import ParameterError, field_error
from .builder import DmpDiagram, build_dmp_diagram

log = logging.getLogger(__name__)

THESIS = "thesis"
EXACT = "exact"
FIXED_STEP = (THESIS, EXACT)  # the integrators that build the Diagram in discrete mode
ACCURACY = 1e-5  # of the error-controlled schemes: far below any fit's imitation error


def simulate_dmp(model_or_diagram, duration=None, samples=None, integrator: str = "runge_kutta3",
                 accuracy: float = ACCURACY, max_step_size: float = 0.1, stats: dict | None = None,
                 **build_options):
    """Simulate a learned model, or a ``DmpDiagram``, and sample its outputs.

    Parameters
    ----------
    model_or_diagram : DmpModel or DmpDiagram
        A model is built with ``build_options``; a given Diagram is sampled by stepping, so it
        stays free to be wired into a station afterwards.
    duration : float, optional
        Simulated seconds; default: the Diagram's or the demonstration's.
    samples : int, optional
        Samples from 0 to ``duration`` inclusive (>= 2); default: the demonstration's count.
    integrator : str
        A Drake ``SimulatorConfig.integration_scheme`` (error-controlled), or ``"thesis"`` /
        ``"exact"``: the fixed-step update with ``dt = duration / (samples - 1)``.
    accuracy, max_step_size : float
        Settings of the error-controlled schemes.
    stats : dict, optional
        Receives ``derivative_evaluations``, ``steps``, ``discrete_updates`` and ``wall_time``
        (seconds of ``AdvanceTo``).
    **build_options
        Arguments of :func:`~drake_dmp.systems.builder.build_dmp_diagram` (``start``, ``goal``, ...).

    Returns
    -------
    Trajectory
        ``t``, positions, velocities, accelerations, orientations ``(T, 3, 3)``, angular
        velocities, and one extra attribute ``phase`` (T,).
    """
    diagram, model, duration, samples = _diagram(model_or_diagram, duration, samples, integrator,
                                                 build_options)
    dt = duration / (samples - 1)
    names = ["dmp.phase"]
    if diagram.position_columns:
        names += ["dmp.position", "dmp.velocity", "dmp.acceleration"]
    log_orientation = model.orientation is not None and diagram.HasOutputPort("dmp.orientation_log")
    if log_orientation:  # the log state, mapped to (R, omega) once after the run (the combiner's formulas)
        names += ["dmp.orientation_log", "dmp.orientation_log_rate"]
    elif model.orientation is not None:
        names += ["dmp.rotation_matrix", "dmp.angular_velocity"]
    # A Diagram can belong to one parent only: a caller's DmpDiagram is sampled by stepping so
    # that it stays free to be wired into a station afterwards; our own one gets log sinks.
    logged = None if diagram is model_or_diagram else _logged_root(diagram, names, dt)
    simulator = Simulator(diagram if logged is None else logged[0])
    if integrator not in FIXED_STEP:
        ApplySimulatorConfig(SimulatorConfig(integration_scheme=integrator, accuracy=accuracy,
                                             max_step_size=max_step_size, use_error_control=True,
                                             target_realtime_rate=0.0), simulator)
    start = time.perf_counter()
    simulator.Initialize()
    if logged is None:
        t, logs = _sample_by_stepping(simulator, diagram, names, duration, samples)
    else:
        t, logs = _read_logs(simulator, logged[1], duration, samples)
    wall = time.perf_counter() - start
    if stats is not None:
        integ = simulator.get_integrator()
        stats.update(derivative_evaluations=int(integ.get_num_derivative_evaluations()),
                     steps=int(integ.get_num_steps_taken()),
                     discrete_updates=int(simulator.get_num_discrete_updates()), wall_time=wall)
    log.info("simulated %s for %.3g s (%s) in %.3g s", diagram.get_name(), duration, integrator, wall)
    traj = Trajectory(t=np.asarray(t), position_columns=diagram.position_columns)
    if diagram.position_columns:
        traj.positions, traj.velocities, traj.accelerations = (
            logs["dmp.position"], logs["dmp.velocity"], logs["dmp.acceleration"])
    if log_orientation:
        traj.orientations, traj.angular_velocities = diagram.systems["orientation.combiner"].motion(
            logs["dmp.orientation_log"], logs["dmp.orientation_log_rate"])
    elif model.orientation is not None:
        traj.orientations = logs["dmp.rotation_matrix"].reshape(-1, 3, 3)
        traj.angular_velocities = logs["dmp.angular_velocity"]
    traj.phase = logs["dmp.phase"][:, 0]
    return traj


def _diagram(model_or_diagram, duration, samples, integrator: str, build_options: dict):
    """``(diagram, model, duration, samples)`` with the defaults filled in and checked; a model is
    built into a Diagram (in discrete mode for the thesis's integrator)."""
    if isinstance(model_or_diagram, DmpDiagram):
        diagram = model_or_diagram
        model = diagram.model
        if integrator in FIXED_STEP and diagram.time_step is None:
            raise field_error(ParameterError, "integrator", integrator,
                              "needs a DmpDiagram built with time_step (or pass the model)")
        duration = diagram.duration if duration is None else duration
    else:
        model = model_or_diagram
        duration = model.duration if duration is None else duration
    samples = model.n_samples if samples is None else samples
    duration = float(duration)
    if not (np.isfinite(duration) and duration > 0):
        raise field_error(ParameterError, "duration", duration, "must be positive")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise field_error(ParameterError, "samples", samples, "must be an integer >= 2")
    if not isinstance(model_or_diagram, DmpDiagram):
        time_step = duration / (samples - 1) if integrator in FIXED_STEP else None
        if integrator == THESIS:  # the caller chose samples and duration, not a step: name those
            _check_thesis_samples(model, duration, samples)
        if integrator == EXACT:
            build_options = {**build_options, "step": EXACT}
        diagram = build_dmp_diagram(model, duration=duration, time_step=time_step, **build_options)
    return diagram, model, duration, samples


def _check_thesis_samples(model, duration: float, samples: int) -> None:
    """:func:`drake_dmp.dmp.dynamics.check_thesis_samples` for every part of ``model`` (the Diagram's
    ``tau``, ``duration / phase_horizon``): a ParameterError naming ``samples``, not ``time_step``."""
    tau = tau_for(duration, model.phase_horizon)
    parts = [model.translation, model.orientation]
    parts += list(getattr(model.orientation, "axes", None) or ())
    for part in parts:
        if part is not None:
            check_thesis_samples(duration, samples, tau, part.gains.alpha_y_dot, part.gains.alpha_y)


def _logged_root(diagram, names, dt):
    """``(root, (sink, sizes))``: ``diagram`` inside a root Diagram whose outputs ``names`` are
    multiplexed into one ``VectorLogSink`` (one publish per sample, not one per output)."""
    builder = DiagramBuilder()
    builder.AddSystem(diagram)
    ports = [diagram.GetOutputPort(n) for n in names]
    sizes = {n: port.size() for n, port in zip(names, ports)}
    mux = builder.AddSystem(Multiplexer(list(sizes.values())))
    mux.set_name("log_outputs")
    for i, port in enumerate(ports):
        builder.Connect(port, mux.get_input_port(i))
    sink = LogVectorOutput(mux.get_output_port(), builder, dt)
    sink.set_name("log[" + ", ".join(names) + "]")
    root = builder.Build()
    root.set_name("simulate_dmp")
    return root, (sink, sizes)


def _read_logs(simulator, logged, duration, samples):
    sink, sizes = logged
    simulator.AdvanceTo(duration)
    context = simulator.get_context()
    sink_log = sink.FindLog(context)
    if sink_log.num_samples() < samples:  # the last publish time rounded past `duration`
        sink.ForcedPublish(sink.GetMyContextFromRoot(context))
    data = sink_log.data().T[:samples]
    ends = np.cumsum(list(sizes.values()))
    logs = dict(zip(sizes, np.split(data, ends[:-1], axis=1)))
    return np.asarray(sink_log.sample_times()[:samples]), logs


def _sample_by_stepping(simulator, diagram, names, duration, samples):
    """Advance to each sample time and evaluate the outputs (same values as the log sinks)."""
    t = np.linspace(0.0, duration, samples)
    context = simulator.get_context()  # the simulator's root is `diagram` itself
    logs = {n: np.empty((samples, diagram.GetOutputPort(n).size())) for n in names}
    for k, t_k in enumerate(t):
        if k:
            simulator.AdvanceTo(t_k)
        for name in names:
            logs[name][k] = diagram.GetOutputPort(name).Eval(context)
    return t, logs
