"""The forcing term (thesis eq. 2.4 / 2.11 / 2.15 / 2.19) as a Drake LeafSystem.

``F(x) = x (S(g) phi(x) + b(g))`` with ``phi`` the normalised basis mix of the learned weights;
the formula is :func:`drake_dmp.dmp.dynamics.forcing` and the spatial scaling ``(S, b)`` comes
from :func:`drake_dmp.dmp.dynamics.scaling_terms` (through the learned model's
``scaling_terms(start, goal)``), the same functions the learner and the numpy rollout call.

``(S, b)`` depends on the goal only, so it lives in a cache entry whose sole prerequisite is the
``goal`` input: during a simulation with a fixed goal it is computed once, not once per
derivative evaluation.  The ``forcing`` output itself is cached by Drake per context, so the basis
activations are evaluated once per evaluation of the phase.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import ValueProducer

from ..dmp.dynamics import forcing
from .collectable import LeafSystem, weak_method
from .common import check_array

ScalingFn = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


class ForcingTerm(LeafSystem):
    """Input ``phase`` (1) and ``goal`` (``goal_size``, optional); output ``forcing`` (D).

    Args:
        weights: learned weights ``(N, D)``.
        centers, widths: basis centres ``c`` and width coefficients ``h`` ``(N,)``.
        scaling: ``goal -> (S (D, D), b (D,))``; for translation ``goal`` is the goal position,
            for orientation the goal quaternion ``(w, x, y, z)``.
        default_goal: used while ``goal`` is not connected.
        phases: size of the ``phase`` input; the output is ``F`` at each phase, concatenated
            (``phases * D``; the exact step reads it at the start, middle and end of each step).
        with_goal: append the goal in use (input or ``default_goal``) to the output, for a
            consumer without optional inputs (the exact step's C++ ``AffineSystem``).
    """

    def __init__(self, weights, centers, widths, scaling: ScalingFn, default_goal, phases: int = 1,
                 with_goal: bool = False):
        super().__init__()
        self.weights = check_array("weights", weights, (-1, -1))
        n_basis, dim = self.weights.shape
        self.centers = check_array("centers", centers, (n_basis,))
        self.widths = check_array("widths", widths, (n_basis,))
        self.default_goal = check_array("default_goal", default_goal, (-1,))
        self._scaling = scaling
        self.dim = dim
        self.phases = int(phases)
        self._with_goal = bool(with_goal)
        self.phase_port = self.DeclareVectorInputPort("phase", self.phases)
        self.goal_port = self.DeclareVectorInputPort("goal", self.default_goal.size)
        self._scaling_cache = self.DeclareCacheEntry(
            "scaling (S, b) of the forcing term for the current goal",
            ValueProducer(allocate=lambda: AbstractValue.Make((np.eye(dim), np.zeros(dim))),
                          calc=weak_method(self._calc_scaling)),
            {self.goal_port.ticket()})
        self.forcing_port = self.DeclareVectorOutputPort(
            "forcing", self.phases * dim + (self.default_goal.size if with_goal else 0), self._calc_forcing,
            {self.phase_port.ticket(), self._scaling_cache.ticket(), self.goal_port.ticket()})

    def goal(self, context) -> np.ndarray:
        if self.goal_port.HasValue(context):
            return np.asarray(self.goal_port.Eval(context), dtype=float)
        return self.default_goal

    def _calc_scaling(self, context, value):
        scale, offset = self._scaling(self.goal(context))
        value.set_value((np.asarray(scale, dtype=float), np.asarray(offset, dtype=float)))

    def scaling_terms(self, context) -> tuple[np.ndarray, np.ndarray]:
        """The cached ``(S, b)`` for the context's goal."""
        return self._scaling_cache.Eval(context)

    def _calc_forcing(self, context, output):
        x = self.phase_port.Eval(context)
        scale, offset = self.scaling_terms(context)
        value = forcing(x, self.weights, self.centers, self.widths, scale, offset).reshape(-1)
        output.SetFromVector(np.concatenate([value, self.goal(context)]) if self._with_goal else value)
