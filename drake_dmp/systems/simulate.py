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

A model simulated ``"exact"`` without goal input and phase stopping (nothing could be connected)
runs as the open-loop Diagram of :mod:`.open_loop` (one C++ ``AffineSystem`` fed a precomputed
forcing sequence), the others as the builder's ``DmpDiagram``.  The fixed-step runs of a model
(Diagram, log sink and ``Simulator``) are kept, the last :data:`CACHED_RUNS`, keyed by the
pickled model, span, integrator and options: an identical later call resets the context to the
default one and simulates again without building; :func:`clear_cache` forgets them.
"""

from __future__ import annotations

import collections
import dataclasses as dc
import logging
import pickle
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig

from ..dmp.dynamics import check_thesis_samples
from ..dmp.model import Trajectory
from ..dmp.phase import tau_for
from ..errors import ParameterError, field_error
from .builder import DmpDiagram, DmpDiagramOptions, build_dmp_diagram
from .common import run_and_read_log
from .open_loop import covers, open_loop_diagram

log = logging.getLogger(__name__)

THESIS = "thesis"
EXACT = "exact"
FIXED_STEP = (THESIS, EXACT)  # the integrators that build the Diagram in discrete mode
ACCURACY = 1e-5  # of the error-controlled schemes: far below any fit's imitation error
CACHED_RUNS = 8  # fixed-step runs kept for repeated calls (a few hundred kB of Drake objects each)
_RUNS: collections.OrderedDict = collections.OrderedDict()  # pickled (model, span, options) -> run


def simulate_dmp(model_or_diagram, duration=None, samples=None, integrator: str = "runge_kutta3",
                 accuracy: float = ACCURACY, max_step_size: float = 0.1, stats: dict | None = None,
                 **build_options):
    """Simulate a learned model, or a ``DmpDiagram``, and sample its outputs.

    Parameters
    ----------
    model_or_diagram : DmpModel or DmpDiagram
        A model is built with ``build_options`` (with a fixed-step ``integrator`` the built run is
        kept for an identical later call, see the module doc); a given Diagram is sampled by
        stepping, so it stays free to be wired into a station afterwards.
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
    if isinstance(model_or_diagram, DmpDiagram):
        return _simulate_given(model_or_diagram, duration, samples, integrator, accuracy, max_step_size, stats)
    model = model_or_diagram
    duration, samples = _span(model, model.duration if duration is None else duration, samples)
    if integrator not in FIXED_STEP:  # error-controlled: the integrator's state would carry over
        return _logged_run(model, duration, samples, integrator, (accuracy, max_step_size), build_options).run(stats)
    key = _run_key(model, duration, samples, integrator, build_options)
    run = _RUNS.pop(key, None)
    if run is None:
        if integrator == EXACT and covers(model, build_options):
            run = open_loop_diagram(model, duration, samples, DmpDiagramOptions(**build_options))
        else:
            run = _logged_run(model, duration, samples, integrator, (accuracy, max_step_size), build_options)
    if key is not None:
        _RUNS[key] = run
        while len(_RUNS) > CACHED_RUNS:
            _RUNS.popitem(last=False)
    return run.run(stats)


def _run_key(model, duration: float, samples: int, integrator: str, build_options: dict) -> bytes | None:
    """The cache key of a fixed-step run: everything it is built from, pickled (so a model changed
    in place is a new key); ``None`` when something does not pickle (then nothing is kept)."""
    try:
        return pickle.dumps((model, duration, samples, integrator, sorted(build_options.items())),
                            protocol=pickle.HIGHEST_PROTOCOL)
    except (pickle.PicklingError, TypeError, AttributeError):
        return None


def clear_cache() -> None:
    """Forget the fixed-step runs :func:`simulate_dmp` keeps, so that the next call builds anew."""
    _RUNS.clear()


def _logged_run(model, duration: float, samples: int, integrator: str, settings: tuple, build_options: dict):
    """``model``'s Diagram built for ``integrator`` with a log sink of its sampled outputs inside
    (not in a root Diagram around it: one level less for the Simulator to step), and its Simulator."""
    options = {**build_options, "log_period": duration / (samples - 1)}
    diagram, model, duration, samples = _diagram(model, duration, samples, integrator, options)
    simulator = Simulator(diagram)
    _configure(simulator, integrator, *settings)
    return _LoggedRun(diagram, integrator, duration, samples, simulator, diagram.log_sink, diagram.log_sizes)


@dc.dataclass
class _LoggedRun:
    """A DmpDiagram in a root Diagram with one log sink of its outputs, and the root's Simulator."""

    diagram: DmpDiagram
    integrator: str
    duration: float
    samples: int
    simulator: Simulator
    sink: object
    sizes: dict

    def run(self, stats: dict | None = None):
        """Simulate from the default context (time 0, the start) and sample the outputs."""
        diagram, simulator = self.diagram, self.simulator
        start = time.perf_counter()
        t, data = run_and_read_log(simulator, self.sink, self.duration, self.samples)
        logs = dict(zip(self.sizes, np.split(data, np.cumsum(list(self.sizes.values()))[:-1], axis=1)))
        wall = time.perf_counter() - start
        _stats(simulator, stats, wall)
        log.info("simulated %s for %.3g s (%s) in %.3g s", diagram.get_name(), self.duration, self.integrator, wall)
        return _trajectory(diagram, t, logs)


def _configure(simulator, integrator: str, accuracy: float, max_step_size: float) -> None:
    """An error-controlled ``integrator`` by name (a fixed-step Diagram needs none)."""
    if integrator not in FIXED_STEP:
        ApplySimulatorConfig(SimulatorConfig(integration_scheme=integrator, accuracy=accuracy,
                                             max_step_size=max_step_size, use_error_control=True,
                                             target_realtime_rate=0.0), simulator)


def _stats(simulator, stats: dict | None, wall: float) -> None:
    if stats is not None:
        integ = simulator.get_integrator()
        stats.update(derivative_evaluations=int(integ.get_num_derivative_evaluations()),
                     steps=int(integ.get_num_steps_taken()),
                     discrete_updates=int(simulator.get_num_discrete_updates()), wall_time=wall)


def _simulate_given(diagram, duration, samples, integrator: str, accuracy: float, max_step_size: float,
                    stats: dict | None):
    """A caller's DmpDiagram, sampled by stepping so that it stays free to be wired into a station
    afterwards (a Diagram can belong to one parent only)."""
    diagram, _, duration, samples = _diagram(diagram, duration, samples, integrator, {})
    names = diagram.sampled_outputs()
    simulator = Simulator(diagram)
    _configure(simulator, integrator, accuracy, max_step_size)
    start = time.perf_counter()
    simulator.Initialize()
    t, logs = _sample_by_stepping(simulator, diagram, names, duration, samples)
    wall = time.perf_counter() - start
    _stats(simulator, stats, wall)
    log.info("simulated %s for %.3g s (%s) in %.3g s", diagram.get_name(), duration, integrator, wall)
    return _trajectory(diagram, t, logs)


def _trajectory(diagram, t, logs):
    """The model's ``Trajectory`` of the sampled outputs ``logs``."""
    model = diagram.model
    steps = diagram.step_ports
    traj = Trajectory(t=np.asarray(t), position_columns=diagram.position_columns)
    if "translation" in steps:
        traj.positions, traj.velocities, traj.accelerations = diagram.step_motion(
            "translation", logs[steps["translation"]])
    elif diagram.position_columns:
        traj.positions, traj.velocities, traj.accelerations = (
            logs["dmp.position"], logs["dmp.velocity"], logs["dmp.acceleration"])
    if "orientation.log" in steps:
        log_y, log_v, _ = diagram.step_motion("orientation.log", logs[steps["orientation.log"]])
        traj.orientations, traj.angular_velocities = diagram.systems["orientation.combiner"].motion(log_y, log_v)
    elif "dmp.orientation_log" in logs:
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
    duration, samples = _span(model, duration, samples)
    if not isinstance(model_or_diagram, DmpDiagram):
        time_step = duration / (samples - 1) if integrator in FIXED_STEP else None
        if integrator == THESIS:  # the caller chose samples and duration, not a step: name those
            _check_thesis_samples(model, duration, samples)
        if integrator == EXACT:
            build_options = {**build_options, "step": EXACT}
        diagram = build_dmp_diagram(model, duration=duration, time_step=time_step, **build_options)
    return diagram, model, duration, samples


def _span(model, duration, samples) -> tuple[float, int]:
    """``(duration, samples)`` checked, ``samples`` defaulting to the demonstration's count."""
    samples = model.n_samples if samples is None else samples
    duration = float(duration)
    if not (np.isfinite(duration) and duration > 0):
        raise field_error(ParameterError, "duration", duration, "must be positive")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise field_error(ParameterError, "samples", samples, "must be an integer >= 2")
    return duration, int(samples)


def _check_thesis_samples(model, duration: float, samples: int) -> None:
    """:func:`drake_dmp.dmp.dynamics.check_thesis_samples` for every part of ``model`` (the Diagram's
    ``tau``, ``duration / phase_horizon``): a ParameterError naming ``samples``, not ``time_step``."""
    tau = tau_for(duration, model.phase_horizon)
    parts = [model.translation, model.orientation]
    parts += list(getattr(model.orientation, "axes", None) or ())
    for part in parts:
        if part is not None:
            check_thesis_samples(duration, samples, tau, part.gains.alpha_y_dot, part.gains.alpha_y)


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
