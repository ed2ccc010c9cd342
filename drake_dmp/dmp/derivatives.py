"""Time derivatives of sampled demonstrations (the inputs of 2.8 and 2.16).

Times may be non-uniform.  Velocities are second-order central differences
(``numpy.gradient`` with second-order one-sided ends) and accelerations the same operator
applied to the velocities.  ``smooth`` is an optional Savitzky-Golay window in *seconds*
(scipy's ``savgol_filter``, cubic), for spiky data such as the thesis's joystick recordings:
the signal is smoothed before each differentiation.  It is applied on the sample index, so it
assumes roughly uniform sampling (resample first otherwise).
"""

from __future__ import annotations

import logging

import numpy as np

from ..errors import ParameterError, field_error
from . import so3

log = logging.getLogger(__name__)


def _window(t: np.ndarray, smooth: float | None) -> int | None:
    if smooth is None:
        return None
    if not (np.isfinite(smooth) and smooth > 0):
        raise field_error(ParameterError, "smooth", smooth, "must be a positive window in seconds")
    dt = float(np.median(np.diff(t)))
    n = round(smooth / dt) | 1  # odd
    n = min(n, len(t) if len(t) % 2 else len(t) - 1)
    if n < 5:
        log.warning("smooth=%s s spans fewer than 5 samples (dt=%.3g s): derivatives are not smoothed", smooth, dt)
        return None
    return n


def _smooth(y: np.ndarray, window: int | None) -> np.ndarray:
    if window is None:
        return y
    from scipy.signal import savgol_filter  # imported here: scipy.signal costs ~0.6 s to import

    return savgol_filter(y, window, 3, axis=0, mode="interp")


def time_derivatives(t, y, smooth: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(v, a)`` of samples ``y (T, ...)`` at times ``t (T,)``."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    w = _window(t, smooth)
    order = 2 if len(t) >= 3 else 1
    v = np.gradient(_smooth(y, w), t, axis=0, edge_order=order)
    a = np.gradient(_smooth(v, w), t, axis=0, edge_order=order)
    return v, a


def angular_velocity(t, r, smooth: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """World-frame ``(omega, omega_dot)`` of rotations ``r (T, 3, 3)``, with ``R_dot = [omega]x R``.

    ``log(R_{i+1} R_i^T) / dt_i`` is the (exact, for a constant rate) angular velocity at the
    midpoint of each interval; it is interpolated linearly onto the samples (extrapolated at the
    ends), which is second-order accurate, then differentiated like :func:`time_derivatives`.
    """
    t = np.asarray(t, dtype=float)
    r = np.asarray(r, dtype=float)
    dt = np.diff(t)
    mid = so3.rotation_error(r[1:], r[:-1]) / dt[:, None]
    if len(t) == 2:
        omega = np.repeat(mid, 2, axis=0)
    else:
        h1, h2 = dt[:-1, None], dt[1:, None]
        inner = (h2 * mid[:-1] + h1 * mid[1:]) / (h1 + h2)
        first = mid[0] - (mid[1] - mid[0]) * dt[0] / (dt[0] + dt[1])
        last = mid[-1] + (mid[-1] - mid[-2]) * dt[-1] / (dt[-1] + dt[-2])
        omega = np.concatenate([first[None], inner, last[None]])
    w = _window(t, smooth)
    omega = _smooth(omega, w)
    order = 2 if len(t) >= 3 else 1
    omega_dot = np.gradient(omega, t, axis=0, edge_order=order)
    return omega, omega_dot
