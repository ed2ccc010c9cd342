"""The translational transformation system (thesis eq. 2.3 / 2.12, update 2.13) as a LeafSystem.

``tau^2 dv/dt = alpha_y_dot (alpha_y (g - y) - tau v) + F + tau^2 c``, ``dy/dt = v``: the
acceleration is :func:`drake_dmp.dmp.dynamics.transformation_acceleration` (the function the
learner inverts, :func:`~drake_dmp.dmp.dynamics.forcing_target`, 2.8, to build its regression
targets) plus the optional coupling acceleration ``c`` [m/s^2] (:mod:`drake_dmp.dmp.coupling`).
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector

from ..dmp.dynamics import thesis_step, transformation_acceleration
from .collectable import LeafSystem
from .common import (
    TransformationDynamics,
    check_array,
    check_positive,
    check_thesis_step,
    check_time_step,
    optional_tau,
    optional_vector,
)


class TransformationSystem(LeafSystem):
    """State ``(y, v)`` (2D); inputs ``goal``, ``forcing`` (D), ``temporal_scale`` (1, optional),
    ``coupling_acceleration`` (D, optional: added to ``dv/dt``; unconnected: zero).

    Outputs ``position``, ``velocity`` (state only: no direct feedthrough) and ``acceleration``
    (D each).

    Args:
        start: initial position ``y0`` (D,); the movement starts at rest unless
            ``start_velocity`` is given (the thesis's assumption).
        goal: goal used while the ``goal`` input is not connected (default: ``start``).
        dynamics: gains ``alpha_y_dot``, ``alpha_y`` of 2.3, ``tau`` and ``time_step``: ``None``
            for continuous state, ``dt`` for the thesis's semi-implicit Euler update 2.13
            (``v <- v + a dt``, then ``y <- y + v dt`` with the *new* ``v``;
            :func:`drake_dmp.dmp.dynamics.thesis_step`, as the numpy rollout).
    """

    def __init__(self, start, goal=None, dynamics: TransformationDynamics | None = None, start_velocity=None):
        alpha_y_dot, alpha_y, tau, time_step = dc.astuple(dynamics or TransformationDynamics())
        super().__init__()
        start = check_array("start", start, (-1,))
        dim = start.size
        self.default_goal = start.copy() if goal is None else check_array("goal", goal, (dim,))
        velocity = np.zeros(dim) if start_velocity is None else check_array(
            "start_velocity", start_velocity, (dim,))
        self.dim = dim
        self.alpha_y_dot = check_positive("alpha_y_dot", alpha_y_dot)
        self.alpha_y = check_positive("alpha_y", alpha_y)
        self.tau = check_positive("tau", tau)
        self.time_step = check_time_step(time_step)
        check_thesis_step(self.time_step, self.tau, self.alpha_y_dot, self.alpha_y)
        self.goal_port = self.DeclareVectorInputPort("goal", dim)
        self.forcing_port = self.DeclareVectorInputPort("forcing", dim)
        self.temporal_scale_port = self.DeclareVectorInputPort("temporal_scale", 1)
        self.coupling_port = self.DeclareVectorInputPort("coupling_acceleration", dim)
        self._no_coupling = np.zeros(dim)
        initial = BasicVector(np.concatenate([start, velocity]))
        if self.time_step is None:
            self.DeclareContinuousState(initial)
            self._state_of = lambda context: context.get_continuous_state_vector().CopyToVector()
        else:
            self.DeclareDiscreteState(initial)
            self.DeclarePeriodicDiscreteUpdateEvent(self.time_step, 0.0, self._discrete_update)
            self._state_of = lambda context: context.get_discrete_state(0).CopyToVector()
        state_ticket = {self.all_state_ticket()}
        self.position_port = self.DeclareVectorOutputPort(
            "position", dim, lambda c, o: o.SetFromVector(self._state_of(c)[:dim]), state_ticket)
        self.velocity_port = self.DeclareVectorOutputPort(
            "velocity", dim, lambda c, o: o.SetFromVector(self._state_of(c)[dim:]), state_ticket)
        self.acceleration_port = self.DeclareVectorOutputPort(
            "acceleration", dim, lambda c, o: o.SetFromVector(self.acceleration(c)))

    def acceleration(self, context, state=None) -> np.ndarray:
        """``dv/dt`` (2.3 / 2.12) at the context's state, goal, forcing and temporal scale
        (``state``: the context's state vector, if the caller has already copied it)."""
        state = self._state_of(context) if state is None else state
        y, v = state[:self.dim], state[self.dim:]
        goal = optional_vector(self.goal_port, context, self.default_goal)
        force = self.forcing_port.Eval(context)
        tau = optional_tau(self.temporal_scale_port, context, self.tau)
        coupling = optional_vector(self.coupling_port, context, self._no_coupling)
        return transformation_acceleration(goal - y, v, force, tau, self.alpha_y_dot, self.alpha_y) + coupling

    def DoCalcTimeDerivatives(self, context, derivatives):
        state = context.get_continuous_state_vector().CopyToVector()
        derivatives.get_mutable_vector().SetFromVector(
            np.concatenate([state[self.dim:], self.acceleration(context, state)]))

    def _discrete_update(self, context, discrete_state):
        state = context.get_discrete_state(0).CopyToVector()
        y, v = thesis_step(state[:self.dim], state[self.dim:], self.acceleration(context, state), self.time_step)  # 2.13
        discrete_state.get_mutable_vector(0).SetFromVector(np.concatenate([y, v]))

    def set_start(self, context, start, start_velocity=None) -> None:
        """Overwrite the initial state in ``context`` (a new start without rebuilding)."""
        start = check_array("start", start, (self.dim,))
        v = np.zeros(self.dim) if start_velocity is None else check_array(
            "start_velocity", start_velocity, (self.dim,))
        value = np.concatenate([start, v])
        if self.time_step is None:
            context.SetContinuousState(value)
        else:
            context.SetDiscreteState(0, value)


class OptionalInput(LeafSystem):
    """Passes its vector input ``u`` through to output ``y``; ``default`` (zero) while ``u`` is
    unconnected.

    The output depends on the input's ticket only, so when nothing is connected (or a constant)
    it is computed once per context: the exact step's C++ chain reads an optional input at no
    per-step cost.
    """

    def __init__(self, size: int, default=None):
        super().__init__()
        self.input_port = self.DeclareVectorInputPort("u", size)
        value = np.zeros(size) if default is None else check_array("default", default, (size,))
        self.output_port = self.DeclareVectorOutputPort(
            "y", size, lambda c, o: o.SetFromVector(optional_vector(self.input_port, c, value)),
            {self.input_port.ticket()})
