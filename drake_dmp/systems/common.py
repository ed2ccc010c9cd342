"""Small helpers shared by the DMP LeafSystems: optional inputs, validation, the two time modes.

Every DMP system runs in one of two modes, fixed at construction:

* ``time_step=None`` (default): continuous state, integrated by whatever integrator the
  :class:`~pydrake.systems.analysis.Simulator` is configured with (error-controlled RK3 by default
  in :func:`drake_dmp.systems.simulate.simulate_dmp`);
* ``time_step=dt``: discrete state with a periodic update every ``dt`` that *is* the thesis's
  fixed-step scheme (semi-implicit Euler 2.13 / 2.21, exponential-map step 2.23).  Drake applies
  all periodic updates of a Diagram simultaneously from the state before the step, so each update
  sees the phase, forcing and goal of step ``k`` when it computes step ``k + 1``, exactly as the
  thesis's loop does.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

from ..dmp.dynamics import check_thesis_step as check_stable_step
from ..errors import ParameterError, field_error

#: Where in a fixed step the exact step (:mod:`.exact`) reads the phase and forcing: start,
#: middle and end.
STEP_FRACTIONS = (0.0, 0.5, 1.0)


@dc.dataclass(frozen=True)
class TransformationDynamics:
    """Gains of a transformation system (2.3 / 2.14), its temporal scale while the
    ``temporal_scale`` input is unconnected, and its time mode (``time_step``, see above)."""

    alpha_y_dot: float = 25.0
    alpha_y: float = 4.0
    tau: float = 1.0
    time_step: float | None = None


def optional_vector(port, context, default: np.ndarray) -> np.ndarray:
    """The value of an optional vector input port, or ``default`` when it is not connected."""
    if port.HasValue(context):
        return np.asarray(port.Eval(context), dtype=float)
    return default


def optional_tau(port, context, default: float) -> float:
    """Temporal scale ``tau`` from an optional 1-element input port; must stay positive."""
    if port.HasValue(context):
        tau = float(port.Eval(context)[0])
        if not (np.isfinite(tau) and tau > 0.0):
            raise field_error(ParameterError, "temporal_scale", tau, "must be positive and finite")
        return tau
    return default


def check_positive(name: str, value) -> float:
    value = float(value)
    if not (np.isfinite(value) and value > 0.0):
        raise field_error(ParameterError, name, value, "must be positive and finite")
    return value


def check_time_step(time_step) -> float | None:
    return None if time_step is None else check_positive("time_step", time_step)


def check_thesis_step(time_step: float | None, tau: float, alpha_y_dot: float, alpha_y: float) -> None:
    """Refuse a fixed step at which the thesis's update (2.13 / 2.21) diverges: the one check,
    :func:`drake_dmp.dmp.dynamics.check_thesis_step` (Jury's conditions), naming ``time_step``.
    ``tau`` is the constructor's (a ``temporal_scale`` input changes it at run time)."""
    if time_step is not None:
        check_stable_step(time_step, tau, alpha_y_dot, alpha_y)


def check_array(name: str, value, shape: tuple) -> np.ndarray:
    """``value`` as a finite float array of ``shape`` (``-1`` entries match any size)."""
    arr = np.asarray(value, dtype=float)
    ok = arr.ndim == len(shape) and all(s in (-1, a) for s, a in zip(shape, arr.shape))
    if not ok:
        raise field_error(ParameterError, name, arr.shape, f"must have shape {shape}")
    if not np.all(np.isfinite(arr)):
        raise field_error(ParameterError, name, "NaN/inf", "must be finite")
    return arr


def run_and_read_log(simulator, sink, duration: float, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """``(t, data)`` of ``samples`` samples (``data`` a writable ``(samples, size)`` copy) logged by
    ``sink`` (a ``VectorLogSink`` publishing every ``duration / (samples - 1)``) while ``simulator``
    runs from its system's default context (time 0; the log and statistics cleared) to ``duration``."""
    context = simulator.get_mutable_context()
    simulator.get_system().SetDefaultContext(context)
    context.SetTime(0.0)
    sink.FindMutableLog(context).Clear()
    simulator.ResetStatistics()
    simulator.Initialize()
    simulator.AdvanceTo(duration)
    sink_log = sink.FindLog(context)
    if sink_log.num_samples() < samples:  # the last publish time rounded past `duration`
        sink.ForcedPublish(sink.GetMyContextFromRoot(context))
    return np.array(sink_log.sample_times()[:samples]), np.array(sink_log.data().T[:samples])
