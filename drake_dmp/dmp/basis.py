"""Gaussian basis functions of the forcing term (thesis eq. 2.4, 2.6, 2.7).

``psi_k(x) = exp(-h_k (x - c_k)^2)``.  Two placements are offered, both with centres even in
*canonical time* (2.6: ``c_k = exp(-alpha_x T_k)``):

``"thesis"``
    2.6 and 2.7 verbatim: ``T_k = k / N * H`` for ``k = 1..N`` and
    ``h_k = N^(3/2) / (alpha_x c_k)`` (the rule of DeWolf's pydmps, which the thesis follows).
    That width rule was made for a phase that decays little: once ``x`` decays to near zero,
    the late basis functions become very wide in time and the end of a movement is imitated
    badly (the large end errors the thesis reports).

``"even"`` (default)
    ``T_k = (k - 1) / (N - 1) * H``, from the start to the end of the movement, and widths
    chosen so that every basis function has the *same* width in time: near its centre
    ``x - c_k ~= -alpha_x c_k (t - T_k)``, so a standard deviation ``sigma_t`` in time is
    ``h_k = 1 / (2 (sigma_t alpha_x c_k)^2)`` in phase, with ``sigma_t = overlap * dT``.
    The end of a movement is then resolved as finely as its middle.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError, field_error

PLACEMENTS = ("even", "thesis")
DEFAULT_OVERLAP = 0.7
_LOG_FLOOR = -700.0  # exp(-700) ~ 1e-304: next to the largest term (1) it adds nothing


def centers_and_widths(
    n_basis: int,
    alpha_x: float,
    horizon: float,
    placement: str = "even",
    overlap: float = DEFAULT_OVERLAP,
) -> tuple[np.ndarray, np.ndarray]:
    """Centres ``c`` and width coefficients ``h`` (each of shape ``(n_basis,)``)."""
    if not isinstance(n_basis, (int, np.integer)) or n_basis < 1:
        raise field_error(ParameterError, "n_basis", n_basis, "must be a positive integer")
    if not (np.isfinite(horizon) and horizon > 0):
        raise field_error(ParameterError, "phase_horizon", horizon, "must be positive")
    if not (np.isfinite(alpha_x) and alpha_x > 0):
        raise field_error(ParameterError, "alpha_x", alpha_x, "must be positive")
    n = int(n_basis)
    if placement == "thesis":
        t_k = np.arange(1, n + 1) / n * horizon  # 2.6
        c = np.exp(-alpha_x * t_k)
        h = n**1.5 / (alpha_x * c)  # 2.7
        return c, h
    if placement == "even":
        if not (np.isfinite(overlap) and overlap > 0):
            raise field_error(ParameterError, "overlap", overlap, "must be positive")
        t_k = np.linspace(0.0, horizon, n) if n > 1 else np.array([0.5 * horizon])
        d_t = horizon / max(n - 1, 1)
        c = np.exp(-alpha_x * t_k)
        sigma_x = overlap * d_t * alpha_x * c
        h = 1.0 / (2.0 * sigma_x**2)
        return c, h
    raise field_error(ParameterError, "basis_placement", placement, f"must be one of {PLACEMENTS}")


def time_width(c: np.ndarray, h: np.ndarray, alpha_x: float) -> float:
    """The narrowest basis function's standard deviation in canonical time (``t / tau``).

    Near its centre ``x - c_k ~= -alpha_x c_k (t - T_k)``, so ``psi_k`` is a Gaussian in time
    of deviation ``1 / (alpha_x c_k sqrt(2 h_k))`` (``overlap * dT`` for the "even" placement).
    """
    return float(np.min(1.0 / (alpha_x * np.asarray(c) * np.sqrt(2.0 * np.asarray(h)))))


def log_activations(x, c: np.ndarray, h: np.ndarray) -> np.ndarray:
    """``log psi_k(x)``, shape ``x.shape + (N,)``."""
    out = np.subtract(np.asarray(x, dtype=float)[..., None], c)
    np.multiply(out, out, out=out)
    np.multiply(out, -h, out=out)
    return out


def activations(x, c: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Unnormalised activations ``psi_k(x)`` (eq. 2.4), as LWR weights them (2.10/2.25)."""
    out = log_activations(x, c, h)
    return np.exp(out, out=out)


def normalized_activations(x, c: np.ndarray, h: np.ndarray) -> np.ndarray:
    """``psi_k / sum_j psi_j``, computed stably (never 0/0, even far outside the basis)."""
    psi = log_activations(x, c, h)
    psi -= psi.max(axis=-1, keepdims=True)
    np.maximum(psi, _LOG_FLOOR, out=psi)  # exp below ~-708 (subnormal results) is 10x slower
    np.exp(psi, out=psi)
    psi /= psi.sum(axis=-1, keepdims=True)
    return psi


# ---- banded evaluation ----------------------------------------------------------------------
# A Gaussian at more than REACH standard deviations from its centre is below exp(-50) of its
# peak.  Every basis within REACH sigma of x lies within W centres of the centre nearest to x
# (W from the widths, below), so large evaluations only visit a band of 2 W + 2 basis
# functions per sample instead of all N: the result is the dense one to rounding.
REACH = 10.0
_DENSE_BELOW = 20_000  # x.size * N under which the dense formula is used


def _band(c: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    order = np.argsort(c, kind="stable")
    cs = c[order]
    reach = 2.0 * REACH / np.sqrt(2.0 * h[order])
    idx = np.arange(cs.size)
    lo = np.searchsorted(cs, cs - reach, "left")
    hi = np.searchsorted(cs, cs + reach, "right")
    w = int(max((idx - lo).max(), (hi - 1 - idx).max()))
    return order, cs, min(cs.size, 2 * w + 2)


def _banded_log(x: np.ndarray, c: np.ndarray, h: np.ndarray):
    """``(k, log psi)`` of shape ``(M, L)`` for flat ``x``, or ``None`` when the band is not narrow."""
    if x.size * c.size < _DENSE_BELOW:
        return None
    order, cs, width = _band(c, h)
    if 2 * width > c.size:
        return None
    start = np.clip(np.searchsorted(cs, x) - width // 2, 0, c.size - width)
    k = order[start[:, None] + np.arange(width)]
    d = x[:, None] - c[k]
    np.multiply(d, d, out=d)
    np.multiply(d, -h[k], out=d)
    return k, d


def weighted_mean(x, c: np.ndarray, h: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``phi(x) = sum_k psi_k w_k / sum_k psi_k`` (2.4), shape ``x.shape + (D,)``.

    Large inputs are evaluated on bands: monotone ``x`` (a rollout's time grid) in blocks of
    consecutive samples against the window of centres their bands cover (:func:`_blocked_mean`,
    one matrix product per block), other ``x`` per sample (:func:`_banded_log`).  A sample whose
    activations are far below 1 (outside the basis: ``max log psi < 36 - REACH^2 / 2``, or a
    block sum below ``exp(36 - REACH^2 / 2)``) falls back to the dense formula, so what is dropped
    is below ``exp(-36)`` of what is kept.
    """
    x = np.asarray(x, dtype=float)
    flat = x.reshape(-1)
    weights = np.asarray(weights, dtype=float)
    if flat.size * c.size >= _DENSE_BELOW and flat.size > 1:
        step = np.diff(flat)
        if (step <= 0).all() or (step >= 0).all():
            return _blocked_mean(flat, c, h, weights).reshape(x.shape + (weights.shape[1],))
    band = _banded_log(flat, c, h)
    if band is None:
        return normalized_activations(x, c, h) @ weights
    k, lp = band
    top = lp.max(axis=1)
    lp -= top[:, None]
    np.exp(lp, out=lp)
    lp /= lp.sum(axis=1, keepdims=True)
    out = np.stack([np.einsum("ml,ml->m", lp, np.take(weights[:, j], k)) for j in range(weights.shape[1])], axis=1)
    far = top < 36.0 - REACH**2 / 2
    if far.any():
        out[far] = normalized_activations(flat[far], c, h) @ weights
    return out.reshape(x.shape + (weights.shape[1],))


_BLOCK_COST = 2500.0  # a block's overhead in exp-evaluations (~10 us against ~4 ns per exp)


_SORTED: dict = {}  # (c, h) bytes -> (order, sorted c, -h sorted, support envelopes), read-only


def _sorted_basis(c: np.ndarray, h: np.ndarray):
    """Centres sorted ascending, their ``-h`` and where each ``psi_k > exp(-REACH^2 / 2)``.

    ``psi_k`` exceeds ``exp(-REACH^2 / 2)`` only on ``|x - c_k| < REACH / sqrt(2 h_k)``; the
    envelopes ``reach_hi`` (running max of the upper ends) and ``reach_lo`` (running min of the
    lower ends from the right) are nondecreasing, so the centres that matter on ``[a, b]`` lie in
    ``searchsorted(reach_hi, a) .. searchsorted(reach_lo, b)``.  Remembered per basis (a model's
    rollouts reuse it).
    """
    key = (c.tobytes(), h.tobytes())
    hit = _SORTED.get(key)
    if hit is None:
        order = np.argsort(c, kind="stable")
        cs, hs = c[order], h[order]
        sigma = REACH / np.sqrt(2.0 * hs)
        reach_hi = np.maximum.accumulate(cs + sigma)
        reach_lo = np.minimum.accumulate((cs - sigma)[::-1])[::-1]
        hit = (order, cs, -hs, reach_lo, reach_hi)
        for arr in hit:
            arr.setflags(write=False)
        if len(_SORTED) >= 32:  # a handful of bases in one process; start over past that
            _SORTED.clear()
        _SORTED[key] = hit
    return hit


def _blocked_mean(x: np.ndarray, c: np.ndarray, h: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """:func:`weighted_mean` of monotone flat ``x``: ``psi`` (unshifted, ``<= 1``) on each block's
    window of centres, times ``[w, 1]`` in one product (numerator and ``sum psi``).

    ``x`` is cut into ``B ~ sqrt(M N / 2500)`` blocks of equal length (a block's cost is its
    samples times its window, plus ~10 us, the price of ~2500 of those elements); each block's
    window holds every centre whose ``psi`` exceeds ``exp(-REACH^2 / 2)`` somewhere in the block
    (:func:`_sorted_basis`), so this is the dense formula to rounding wherever the sum is not tiny
    (checked: dense there).
    """
    order, cs, hs, reach_lo, reach_hi = _sorted_basis(np.asarray(c, dtype=float), np.asarray(h, dtype=float))
    n = c.size
    wext = np.empty((n, weights.shape[1] + 1))
    wext[:, :-1], wext[:, -1] = weights[order], 1.0
    blocks = int(min(x.size, max(1, round(np.sqrt(x.size * n / _BLOCK_COST)))))
    bounds = np.linspace(0, x.size, blocks + 1).astype(int)
    ends = np.stack([x[bounds[:-1]], x[bounds[1:] - 1]])
    lo = np.searchsorted(reach_hi, ends.min(axis=0), "left").tolist()
    hi = np.searchsorted(reach_lo, ends.max(axis=0), "right").tolist()
    out = np.empty((x.size, wext.shape[1]))
    for i0, i1, k0, k1 in zip(bounds[:-1].tolist(), bounds[1:].tolist(), lo, hi):
        if k1 <= k0:  # no centre reaches the block: all far (dense below)
            out[i0:i1] = 0.0
            continue
        lp = np.subtract.outer(x[i0:i1], cs[k0:k1])
        np.multiply(lp, lp, out=lp)
        np.multiply(lp, hs[k0:k1], out=lp)
        np.maximum(lp, _LOG_FLOOR, out=lp)  # exp below ~-708 (subnormal results) is 10x slower
        np.exp(lp, out=lp)
        np.matmul(lp, wext[k0:k1], out=out[i0:i1])
    total = out[:, -1]
    phi = out[:, :-1]
    far = total < np.exp(36.0 - REACH**2 / 2)
    if far.any():
        total[far] = 1.0  # (these rows are replaced below; no division by zero)
    phi /= total[:, None]
    if far.any():
        phi[far] = normalized_activations(x[far], c, h) @ weights
    return phi


def activation_sums(x, c: np.ndarray, h: np.ndarray, columns: np.ndarray) -> np.ndarray:
    """``sum_i psi_k(x_i) columns[i]`` for every basis ``k``: ``(M,)``, ``(M, C)`` -> ``(N, C)``.

    The sums of LWR (2.28).  Banded for large inputs (terms below ``exp(-50)`` dropped).
    """
    x = np.asarray(x, dtype=float).reshape(-1)
    columns = np.asarray(columns, dtype=float)
    band = _banded_log(x, c, h)
    if band is None:
        return (columns.T @ activations(x, c, h)).T
    k, lp = band
    np.exp(lp, out=lp)
    flat_k = k.reshape(-1)
    return np.stack([np.bincount(flat_k, weights=(lp * columns[:, j, None]).reshape(-1), minlength=c.size)
                     for j in range(columns.shape[1])], axis=1)


def banded_normalized(x, c: np.ndarray, h: np.ndarray):
    """The normalised activations ``phi`` of 2.4 (as :func:`weighted_mean` blends them) on a band.

    Returns ``(order, start, phi, total)``: ``phi[i, j]`` is ``phi_k(x_i)`` for
    ``k = order[start[i] + j]`` (``order`` sorts the centres ascending), ``phi`` of shape
    ``(M, L)``, and ``total[i] = sum_k psi_k(x_i)`` (so ``phi * total[:, None]`` are the
    unnormalised ``psi`` LWR weights with).  Every sample's activations outside its band are below
    ``exp(-36)`` of the largest (checked, as in :func:`weighted_mean`); when the basis is too wide
    for a band, ``L = N`` (dense).
    """
    x = np.asarray(x, dtype=float).reshape(-1)
    order, cs, width = _band(c, h)
    if 2 * width > c.size:
        width = c.size
    hs = h[order]
    start = np.clip(np.searchsorted(cs, x) - width // 2, 0, c.size - width)
    cols = start[:, None] + np.arange(width)
    lp = x[:, None] - cs[cols]
    np.multiply(lp, lp, out=lp)
    np.multiply(lp, -hs[cols], out=lp)
    top = lp.max(axis=1)
    lp -= top[:, None]
    np.exp(lp, out=lp)
    total = lp.sum(axis=1)
    lp /= total[:, None]
    total *= np.exp(top)
    far = np.flatnonzero(top < 36.0 - REACH**2 / 2) if width < c.size else np.zeros(0, int)
    if far.size:  # outside the basis: the dense phi, which must still lie in the band
        dense = normalized_activations(x[far], cs, hs)
        inside = np.take_along_axis(dense, cols[far], axis=1)
        if float((dense.sum(axis=1) - inside.sum(axis=1)).max()) > 1e-15:
            order = np.argsort(c, kind="stable")
            psi = log_activations(x, cs, hs)
            top = psi.max(axis=1)
            psi = np.exp(psi - top[:, None])
            total = psi.sum(axis=1)
            return order, np.zeros(x.size, int), psi / total[:, None], total * np.exp(top)
        lp[far] = inside
    return order, start, lp, total
