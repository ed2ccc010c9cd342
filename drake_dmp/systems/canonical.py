"""The canonical system (thesis eq. 2.3, 2.5) as a Drake LeafSystem, with phase stopping.

``tau * dx/dt = -alpha_x * x / (1 + alpha_e * |e|^2)``, ``x(0) = 1``.

The right-hand side without coupling is :func:`drake_dmp.dmp.phase.phase_rate`; the division by
``1 + alpha_e |e|^2`` is the phase stopping of Ijspeert et al. (2013, eq. 17): while the robot
cannot follow (tracking error ``e`` large) the phase, and with it the whole movement, slows down.
With ``alpha_e = 0`` or nothing connected to ``coupling`` this is 2.3 verbatim.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector

from ..dmp.phase import phase, phase_rate
from .collectable import LeafSystem
from .common import STEP_FRACTIONS, check_positive, check_time_step, optional_tau, optional_vector


def stopped_tau(tau, alpha_e: float, e):
    """``tau (1 + alpha_e |e|^2)``: the temporal scale slowed by phase stopping (floats or symbolic)."""
    return tau * (1.0 + alpha_e * (e @ e))


class CanonicalSystem(LeafSystem):
    """Phase ``x``: state 1, input ``temporal_scale`` (optional) and ``coupling`` (optional).

    Args:
        alpha_x: decay gain of 2.3.
        tau: temporal scale used while the ``temporal_scale`` input is not connected.
        alpha_e: phase-stopping gain (0 disables the coupling even when connected).
        coupling_size: size of the tracking-error input ``coupling``.
        time_step: ``None`` for continuous state; ``dt`` for the thesis's fixed-step mode, a
            periodic discrete update ``x <- x exp(-alpha_x dt / tau')`` with
            ``tau' = tau (1 + alpha_e |e|^2)``: the closed-form phase 2.5 that the thesis (and
            ``rollout(method="thesis")``) evaluates at every sample, advanced one step.
    """

    def __init__(self, alpha_x: float = 1.0, tau: float = 1.0, alpha_e: float = 0.0,
                 coupling_size: int = 3, time_step: float | None = None):
        super().__init__()
        self.alpha_x = check_positive("alpha_x", alpha_x)
        self.tau = check_positive("tau", tau)
        self.alpha_e = float(alpha_e)
        self.time_step = check_time_step(time_step)
        self.temporal_scale_port = self.DeclareVectorInputPort("temporal_scale", 1)
        self.coupling_port = self.DeclareVectorInputPort("coupling", int(coupling_size))
        self._no_coupling = np.zeros(int(coupling_size))
        if self.time_step is None:
            self._state = self.DeclareContinuousState(BasicVector(np.ones(1)))
        else:
            self._state = self.DeclareDiscreteState(np.ones(1))
            self.DeclarePeriodicDiscreteUpdateEvent(self.time_step, 0.0, self._discrete_update)
        self.phase_port = self.DeclareStateOutputPort("phase", self._state)
        if self.time_step is not None:  # the phase across the step (the C++ form: exact.canonical_stopping)
            self.phase_step_port = self.DeclareVectorOutputPort(
                "phase_step", len(STEP_FRACTIONS), self._calc_phase_step, {self.all_state_ticket(), self.all_input_ports_ticket()})

    def effective_tau(self, context) -> float:
        """``tau (1 + alpha_e |e|^2)``: the temporal scale slowed by phase stopping."""
        tau = optional_tau(self.temporal_scale_port, context, self.tau)
        if self.alpha_e != 0.0:
            tau = float(stopped_tau(tau, self.alpha_e, optional_vector(self.coupling_port, context, self._no_coupling)))
        return tau

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = context.get_continuous_state_vector().GetAtIndex(0)
        rate = float(phase_rate(x, self.effective_tau(context), self.alpha_x))
        derivatives.get_mutable_vector().SetAtIndex(0, rate)

    def _discrete_update(self, context, discrete_state):
        discrete_state.get_mutable_vector(0).SetAtIndex(0, self.phase_step_port.Eval(context)[-1])

    def _calc_phase_step(self, context, output):
        """``x_k exp(-alpha_x s / tau')`` at ``s`` = :data:`STEP_FRACTIONS` of the step (2.5); the
        last is the update's ``x_{k+1}``."""
        x = context.get_discrete_state(0).GetAtIndex(0)
        steps = self.time_step * np.asarray(STEP_FRACTIONS)
        output.SetFromVector(x * phase(steps, self.effective_tau(context), self.alpha_x))
