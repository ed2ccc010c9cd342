"""Locally Weighted Regression of the forcing-term weights (thesis 2.9/2.10, 2.17/2.18, 2.24-2.28).

Each basis function ``k`` and dimension ``d`` solves its own weighted least-squares problem
(2.24/2.27)::

    min_w  sum_i psi_k(x_i) (f_id - x_i b_id - w s_id)^2,    s_id = x_i S_dd

whose solution is 2.28, ``w_kd = sum_i psi_ik s_id r_id / sum_i psi_ik s_id^2`` with the
residual target ``r = f - x b``.  ``S`` (diagonal while learning) and ``b`` come from
:func:`.dynamics.scaling_terms`; for the thesis's per-axis scaling ``S_dd = g_d - y0_d`` and
``b = 0``, which is 2.9 verbatim.  Rows from several demonstrations are simply stacked (the
``t^p`` of 2.9/2.10), each with its own ``x``, ``S`` and ``b``.

The sums for all ``k`` and ``d`` are one call of :func:`.basis.activation_sums` (banded).  A basis function that sees no data
(its activations underflow) has a zero denominator: a tiny ridge relative to the largest
denominator keeps the weight finite (it becomes ~0), never NaN or inf.
"""

from __future__ import annotations

import numpy as np

from .basis import activation_sums

RIDGE = 1e-12


def lwr_weights(x, targets, scale_diag, offset, centers, widths, ridge: float = RIDGE) -> np.ndarray:
    """Weights ``(N, D)`` from stacked phases ``x (M,)`` and forcing targets ``targets (M, D)``.

    ``scale_diag`` and ``offset`` are ``(M, D)`` (or broadcastable): the diagonal of ``S`` and
    the offset ``b`` of each row's demonstration.
    """
    x = np.asarray(x, dtype=float)
    f = np.asarray(targets, dtype=float)
    s = x[:, None] * np.broadcast_to(np.asarray(scale_diag, float), f.shape)
    r = f - x[:, None] * np.broadcast_to(np.asarray(offset, float), f.shape)
    d = f.shape[1]
    sums = activation_sums(x, centers, widths, np.concatenate([s * r, s * s], axis=1))  # (N, 2D)
    num, den = sums[:, :d], sums[:, d:]
    eps = ridge * max(float(den.max(initial=0.0)), 1e-300) + 1e-300
    return num / (den + eps)
