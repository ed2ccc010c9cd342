"""Canonical system (thesis eq. 2.3, 2.5) and the time base.

Time base
---------
The canonical system is ``tau * dx/dt = -alpha_x * x`` with ``x(0) = 1``, so
``x(t) = exp(-alpha_x * t / tau)`` (2.5 with ``t -> t / tau``).  A learned model stores a
*phase horizon* ``H``: the canonical time that the demonstrated duration ``T`` maps onto, so
``tau = T / H`` and the phase at the end of the demonstration is ``exp(-alpha_x * H)``.

* default: ``H = 5`` whatever ``T`` is, so the forcing term (which carries a factor ``x``) has
  decayed to ``exp(-5) = 0.7 %`` by the end of *any* demonstration, a 2-second stroke or a
  60-second task, and the DMP converges to the goal on time;
* ``thesis`` preset: ``H = T`` in seconds (``tau = 1`` for the demonstrated duration), which is
  eq. 2.5 verbatim: ``x = exp(-alpha_x * t)``.

A new duration ``T'`` is a temporal scaling ``tau' = T' / H`` (thesis 2.1.2).
"""

from __future__ import annotations

import numpy as np

DEFAULT_PHASE_HORIZON = 5.0


def tau_for(duration: float, horizon: float) -> float:
    """Temporal scale ``tau`` that maps a movement of ``duration`` seconds onto ``horizon``."""
    return float(duration) / float(horizon)


def phase(t, tau: float, alpha_x: float):
    """Closed-form phase ``x(t) = exp(-alpha_x t / tau)`` (eq. 2.5), vectorised over ``t`` (floats, or
    symbolic expressions for the C++ systems of ``drake_dmp.systems.exact``)."""
    t = np.asarray(t)
    return np.exp(-alpha_x * (t if t.dtype == object else t.astype(float)) / tau)


def phase_rate(x, tau: float, alpha_x: float):
    """Right-hand side of the canonical system, ``dx/dt = -alpha_x x / tau`` (eq. 2.3)."""
    return -alpha_x * np.asarray(x, dtype=float) / tau
