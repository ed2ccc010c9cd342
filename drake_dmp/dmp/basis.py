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
    np.exp(psi, out=psi)
    psi /= psi.sum(axis=-1, keepdims=True)
    return psi
