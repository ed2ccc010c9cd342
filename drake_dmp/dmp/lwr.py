"""Regression of the forcing-term weights: LWR (thesis 2.9/2.10, 2.17/2.18, 2.24-2.28) or global ridge.

Both fit the forcing term the rollout evaluates (2.4/2.11, :func:`.dynamics.forcing`)::

    F_d(x) = x (S_dd phi(x) . w_d + b_d)

to the forcing targets ``f`` of the demonstration(s); ``S`` (diagonal while learning) and ``b``
come from :func:`.dynamics.scaling_terms`; for the thesis's per-axis scaling ``S_dd = g_d - y0_d``
and ``b = 0``.  Rows from several demonstrations are simply stacked (the ``t^p`` of 2.9/2.10),
each with its own ``x``, ``S`` and ``b``.  With ``s_id = x_i S_dd`` and the residual target
``r = f - x b``:

``"lwr"`` (:func:`lwr_weights`, the thesis)
    Each basis function ``k`` solves its own weighted least-squares problem (2.24/2.27),
    ``min_w sum_i psi_k(x_i) (r_id - w s_id)^2``, whose solution is 2.28,
    ``w_kd = sum_i psi_ik s_id r_id / sum_i psi_ik s_id^2``.  Each weight is a local average of
    the target shape ``r / s``: the rollout's normalised blend of such averages smooths the shape
    by about the basis width (a bias ~ ``sigma_t^2 f''``) and, at the start, where the first
    basis only sees one side, by ``~ sigma_t f'``.
``"global"`` (:func:`global_weights`; the weights fitted jointly, the batch least squares that
    Ijspeert et al. 2013 name as the alternative to LWR and that Fabisch's movement_primitives
    uses: ``w = pinv(X X^T + lambda I) X F`` with the normalised activations as features)
    One ridge least-squares problem per dimension over all bases::

        min_w  sum_i (s_id phi(x_i) . w_d - r_id)^2 + sum_k lambda_kd (w_kd - v_kd)^2

    with ``phi`` the normalised activations of 2.4 that the rollout blends and ``v`` the LWR
    weights (2.28): the weights *interpolate* the target shape instead of averaging it.  The
    ridge pulls toward the LWR weights, not toward 0, because the weights are values of the
    target shape ``r / s`` (of order ``K``), not small coefficients: a pull to 0 made every
    basis function lying between samples (``N`` > samples) dip to 0 and the forcing ring between
    the samples; toward LWR those directions take the LWR weights (local averages of the nearest
    samples' targets) and the problem stays well posed for any ``N``.  That does not keep the
    demonstrated *shape* between samples: with bases much narrower than the sample spacing both
    regressions only see the forcing at the samples and the rollout's forcing steps from one
    sample's value to the next (``fit`` warns, :data:`.learn.NARROW_BASIS`).  ``lambda_kd = ridge (G_kk,d + 1e-12 max_k G_kk,d)`` is relative to each basis
    function's own diagonal entry of the normal matrix (ridge on standardised features), so it
    depends neither on the units of ``f`` nor on how far the phase has decayed under basis
    ``k``; ``GLOBAL_RIDGE = 1e-6`` keeps every eigenvalue of ``G + Lambda`` at least 1e-6 of the
    smallest diagonal entry, far inside the range where the fit does not depend on it.  The normal matrix
    ``G_d = sum_i s_id^2 phi(x_i) phi(x_i)^T`` is banded (a Gaussian is negligible a few widths
    away; ``phi`` below ``exp(-36)`` of a sample's largest is dropped, ~ +-8.5 sigma), so it is
    accumulated on the band of :func:`.basis.banded_normalized` and solved with
    ``scipy.linalg.solveh_banded`` (banded Cholesky, ``O(N L^2)``), never a dense ``N x N``
    inverse; when every row's scale is a multiple of one column (one demonstration) the
    dimensions share one band and one factorisation.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError, field_error
from .basis import activation_sums, banded_normalized

RIDGE = 1e-12
GLOBAL_RIDGE = 1e-6
REGRESSIONS = ("lwr", "global")
_CHUNK = 8192  # samples per accumulation step of the normal matrix (bounds the temporaries)
CUT = float(np.exp(-36.0))


def _rows(x, targets, scale_diag, offset):
    x = np.asarray(x, dtype=float)
    f = np.asarray(targets, dtype=float)
    s = x[:, None] * np.broadcast_to(np.asarray(scale_diag, float), f.shape)
    r = f - x[:, None] * np.broadcast_to(np.asarray(offset, float), f.shape)
    return x, s, r


def lwr_weights(x, targets, scale_diag, offset, centers, widths, ridge: float = RIDGE) -> np.ndarray:
    """Weights ``(N, D)`` from stacked phases ``x (M,)`` and forcing targets ``targets (M, D)`` (2.28).

    ``scale_diag`` and ``offset`` are ``(M, D)`` (or broadcastable): the diagonal of ``S`` and
    the offset ``b`` of each row's demonstration.  A basis function that sees no data (its
    activations underflow) has a zero denominator: a tiny ridge relative to the largest
    denominator keeps the weight finite (it becomes ~0), never NaN or inf.  The sums for all
    ``k`` and ``d`` are one call of :func:`.basis.activation_sums` (banded).
    """
    return _lwr(*_rows(x, targets, scale_diag, offset), centers, widths, ridge)


def _lwr(x, s, r, centers, widths, ridge: float) -> np.ndarray:
    d = r.shape[1]
    sums = activation_sums(x, centers, widths, np.concatenate([s * r, s * s], axis=1))  # (N, 2D)
    return lwr_ratio(sums[:, :d], sums[:, d:], ridge)


def lwr_ratio(num: np.ndarray, den: np.ndarray, ridge: float) -> np.ndarray:
    """2.28's ``w_kd = sum_i psi_ik s_id r_id / sum_i psi_ik s_id^2`` from its sums, with a ridge
    relative to the largest denominator: a basis function that sees no data gets ~0, not NaN."""
    return num / (den + ridge * max(float(den.max(initial=0.0)), 1e-300) + 1e-300)


def global_weights(x, targets, scale_diag, offset, centers, widths, ridge: float = GLOBAL_RIDGE) -> np.ndarray:
    """Weights ``(N, D)`` of the joint ridge least-squares problem (module doc), same arguments as LWR."""
    x, s, r = _rows(x, targets, scale_diag, offset)
    n, dims = np.size(centers), r.shape[1]
    order, start, phi, total = banded_normalized(x, centers, widths)
    # phi below exp(-36) of a sample's largest (~1e-16) is dropped: the band shrinks to the
    # basis functions that matter (~ +-8.5 sigma) and no product underflows into subnormals
    phi[phi < CUT * phi.max(axis=1, keepdims=True)] = 0.0
    start, phi = _narrow(start, phi, n)
    width = phi.shape[1]
    factors, w2 = _common_column(s * s)  # G_d = factors[d] G when the rows' scales agree (one band)
    k = w2.shape[1]
    sums = np.zeros((3 * dims, n))  # LWR numerators and denominators (2.28), then sum_i s r phi
    band = np.zeros((k, width, n))  # upper banded storage: band[., u - o, j] = G[j - o, j]
    for lo in range(0, x.size, _CHUNK):
        sl = slice(lo, lo + _CHUNK)
        p = phi[sl]
        cols = start[sl, None] + np.arange(width)
        sr = s[sl] * r[sl]
        psi = p * total[sl, None]
        row = np.concatenate([sr, s[sl] ** 2], axis=1)
        for j in range(dims):
            sums[j] += np.bincount(cols.ravel(), (psi * row[:, j, None]).ravel(), minlength=n)
            sums[dims + j] += np.bincount(cols.ravel(), (psi * row[:, dims + j, None]).ravel(), minlength=n)
            sums[2 * dims + j] += np.bincount(cols.ravel(), (p * row[:, j, None]).ravel(), minlength=n)
        for o in range(width):
            prod = p[:, : width - o] * p[:, o:]
            c_o = cols[:, o:].ravel()
            for j in range(k):
                band[j, width - 1 - o] += np.bincount(c_o, (prod * w2[sl, j, None]).ravel(), minlength=n)
    num, den, fit_rhs = sums[:dims].T, sums[dims: 2 * dims].T, sums[2 * dims:].T
    prior = lwr_ratio(num, den, RIDGE)  # the LWR weights (2.28)
    out = np.empty((n, dims))
    if factors is None:
        for d in range(dims):
            out[order, d] = _solve(band[d], fit_rhs[:, [d]], prior[:, [d]], ridge)[:, 0]
    else:  # (f_d G + f_d Lambda) w_d = b_d  <=>  (G + Lambda) w_d = b_d / f_d (b_d = 0 when f_d = 0)
        out[order] = _solve(band[0], fit_rhs / np.where(factors == 0.0, 1.0, factors), prior, ridge)
    return out


def _narrow(start: np.ndarray, phi: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Shift each row's band to its first non-zero column and cut every band to the widest non-zero span."""
    nz = phi > 0
    first = nz.argmax(axis=1)
    last = phi.shape[1] - 1 - nz[:, ::-1].argmax(axis=1)
    width = int((last - first).max()) + 1
    new_start = np.minimum(start + first, n - width)
    idx = (new_start - start)[:, None] + np.arange(width)
    out = np.take_along_axis(phi, np.minimum(idx, phi.shape[1] - 1), axis=1)
    out[idx >= phi.shape[1]] = 0.0
    return new_start, out


def _solve(ab: np.ndarray, rhs: np.ndarray, prior: np.ndarray, ridge: float) -> np.ndarray:
    """``w = w_lwr + (G + Lambda)^-1 (rhs - G w_lwr)`` for ``G`` in upper banded storage (module doc)."""
    from scipy.linalg import solveh_banded

    used = np.flatnonzero(ab.max(axis=1) > 1e-20 * max(float(ab[-1].max()), 1e-300))
    ab = ab[used.min():].copy() if used.size else ab[-1:].copy()  # drop the negligible far diagonals
    rhs = rhs - _banded_matvec(ab, prior)
    diag = ab[-1]
    ab[-1] = diag + ridge * (diag + 1e-12 * max(float(diag.max()), 1e-300)) + 1e-300
    try:
        return prior + solveh_banded(ab, rhs, check_finite=False)
    except np.linalg.LinAlgError:
        raise field_error(ParameterError, "ridge", ridge, "the global regression's normal matrix is singular "
                          f"(basis functions the samples do not determine): use a positive ridge, e.g. {GLOBAL_RIDGE:g}")


def _banded_matvec(ab: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``G @ v`` for symmetric ``G`` in upper banded storage ``ab`` (``solveh_banded``'s layout)."""
    u = ab.shape[0] - 1
    v2 = v.reshape(v.shape[0], -1)
    out = ab[u][:, None] * v2
    for o in range(1, u + 1):
        a = ab[u - o, o:][:, None]
        out[:-o] += a * v2[o:]
        out[o:] += a * v2[:-o]
    return out.reshape(v.shape)


def _common_column(w2: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
    """``(factors, column)`` with ``w2[:, d] = factors[d] * column`` when every column is a multiple
    of the largest (one demonstration, or scalings shared by all), else ``(None, w2)``."""
    ref = w2[:, int(np.argmax(np.abs(w2).max(axis=0)))]
    norm = float(ref @ ref)
    if norm == 0.0:
        return None, w2
    factors = (ref @ w2) / norm
    if np.all(np.abs(w2 - ref[:, None] * factors) <= 1e-12 * np.abs(w2).max(axis=0)):
        return factors, ref[:, None]
    return None, w2


def regress(regression: str, x, targets, scale_diag, offset, centers, widths, ridge: float | None = None) -> np.ndarray:
    """The weights by ``regression`` (one of :data:`REGRESSIONS`); ``ridge=None`` is its default."""
    if regression == "lwr":
        return lwr_weights(x, targets, scale_diag, offset, centers, widths, RIDGE if ridge is None else ridge)
    if regression == "global":
        return global_weights(x, targets, scale_diag, offset, centers, widths,
                              GLOBAL_RIDGE if ridge is None else ridge)
    raise field_error(ParameterError, "regression", regression, f"must be one of {REGRESSIONS}")
