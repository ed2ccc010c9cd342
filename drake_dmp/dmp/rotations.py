"""Rotation data at the package's boundary: conversions, checks, sequences and angle helpers.

Quaternions are ``(w, x, y, z)`` here, as in Drake; scipy's ``Rotation`` (``(x, y, z, w)``) is
called with ``scalar_first=True``.  Arrays go through scipy (imported by the first such call, as
in the whole dmp layer: the cli starts without scipy); one quaternion or matrix takes a
plain-float formula, because a rollout converts a few of them per movement and one scipy call
costs about a hundred times more than the formula.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DemonstrationError, field_error
from .so3 import matrix_to_euler_zyx


def quat_to_matrix(q) -> np.ndarray:
    """Quaternions ``(w, x, y, z)`` ``(..., 4)`` -> rotation matrices ``(..., 3, 3)`` (normalised first)."""
    q = np.asarray(q, dtype=float)
    if q.shape == (4,):
        w, x, y, z = q.tolist()
        s = 2.0 / (w * w + x * x + y * y + z * z)
        return np.array([[1.0 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
                         [s * (x * y + w * z), 1.0 - s * (x * x + z * z), s * (y * z - w * x)],
                         [s * (x * z - w * y), s * (y * z + w * x), 1.0 - s * (x * x + y * y)]])
    from scipy.spatial.transform import Rotation  # on first use (decisions: start-up)

    return Rotation.from_quat(q.reshape(-1, 4), scalar_first=True).as_matrix().reshape(q.shape[:-1] + (3, 3))


def matrix_to_quat(r) -> np.ndarray:
    """Rotation matrices ``(..., 3, 3)`` -> unit quaternions ``(w, x, y, z)`` with ``w >= 0``."""
    r = np.asarray(r, dtype=float)
    if r.shape != (3, 3):
        from scipy.spatial.transform import Rotation  # on first use (decisions: start-up)

        q = Rotation.from_matrix(r.reshape(-1, 3, 3), assume_valid=True).as_quat(scalar_first=True)
        return np.where(q[:, :1] < 0, -q, q).reshape(r.shape[:-2] + (4,))
    (a, b, c), (d, e, f), (g, h, i) = r.tolist()  # Shepperd: the largest of 4w^2, 4x^2, ... first
    tr = a + e + i
    if tr >= max(a, e, i):
        s = 2.0 * math.sqrt(max(1.0 + tr, 0.0))
        q = (0.25 * s, (h - f) / s, (c - g) / s, (d - b) / s)
    elif a >= e and a >= i:
        s = 2.0 * math.sqrt(max(1.0 + a - e - i, 0.0))
        q = ((h - f) / s, 0.25 * s, (b + d) / s, (c + g) / s)
    elif e >= i:
        s = 2.0 * math.sqrt(max(1.0 + e - a - i, 0.0))
        q = ((c - g) / s, (b + d) / s, 0.25 * s, (f + h) / s)
    else:
        s = 2.0 * math.sqrt(max(1.0 + i - a - e, 0.0))
        q = ((d - b) / s, (c + g) / s, (f + h) / s, 0.25 * s)
    k = math.copysign(1.0 / math.sqrt(sum(v * v for v in q)), q[0])
    return np.array([k * v for v in q])


def quaternion_path(r) -> np.ndarray:
    """Quaternions ``(T, 4)`` of a rotation sequence ``(T, 3, 3)`` with continuous signs
    (``q_i . q_{i-1} >= 0``), the path on S^3 the quaternion DMPs learn."""
    q = matrix_to_quat(r)
    if len(q) < 2:
        return q
    step = np.where(np.sum(q[1:] * q[:-1], axis=-1) < 0, -1.0, 1.0)
    return q * np.concatenate([[1.0], np.cumprod(step)])[:, None]


def euler_zyx_path(r) -> np.ndarray:
    """Euler ZYX angles ``(T, 3)`` (A.7-A.9) of a rotation sequence, each unwrapped over time."""
    return np.unwrap(matrix_to_euler_zyx(r), axis=0)


def nearest_branch(angles, reference) -> np.ndarray:
    """``angles + 2 pi k`` nearest ``reference`` (elementwise)."""
    reference = np.asarray(reference, dtype=float)
    return reference + (np.asarray(angles, dtype=float) - reference + np.pi) % (2 * np.pi) - np.pi


def wrap_angle(angle) -> np.ndarray:
    """``angle`` wrapped into ``[-pi, pi)``."""
    return nearest_branch(angle, 0.0)


def rotation_angle(r_a, r_b) -> np.ndarray:
    """The angle of ``R_a^T R_b`` [rad], from its trace; ``(..., 3, 3) -> (...)``."""
    c = 0.5 * (np.sum(np.asarray(r_a, dtype=float) * np.asarray(r_b, dtype=float), axis=(-2, -1)) - 1.0)
    return np.arccos(np.clip(c, -1.0, 1.0))


def orthonormality_error(r) -> float:
    """``max |R^T R - I|`` over all matrices given."""
    r = np.asarray(r, dtype=float)
    return float(np.max(np.abs(np.swapaxes(r, -1, -2) @ r - np.eye(3))))


def check_rotations(r, field: str, tol: float = 1e-6) -> np.ndarray:
    """Validate matrices ``(..., 3, 3)`` as rotations; raise :class:`DemonstrationError` naming ``field``."""
    r = np.asarray(r, dtype=float)
    if r.shape[-2:] != (3, 3):
        raise field_error(DemonstrationError, field, r.shape, "rotation matrices must be 3x3")
    if not np.all(np.isfinite(r)):
        raise field_error(DemonstrationError, field, "NaN/inf", "rotation matrices must be finite")
    err = np.abs(np.swapaxes(r, -1, -2) @ r - np.eye(3)).max(axis=(-1, -2))
    bad = np.flatnonzero((err.reshape(-1) > tol) | (np.linalg.det(r).reshape(-1) < 0))
    if bad.size:
        raise field_error(DemonstrationError, f"{field}[{bad[0]}]", r.reshape(-1, 3, 3)[bad[0]].round(4).tolist(),
                          "is not a rotation matrix (R^T R != I or det < 0)")
    return r


def check_quaternions(q, field: str) -> np.ndarray:
    """Validate ``(..., 4)`` quaternions and return them normalised; zero norm is an error."""
    q = np.asarray(q, dtype=float)
    if q.shape[-1] != 4:
        raise field_error(DemonstrationError, field, q.shape, "quaternions need 4 components (w, x, y, z)")
    if not np.all(np.isfinite(q)):
        raise field_error(DemonstrationError, field, "NaN/inf", "quaternions must be finite")
    n = np.linalg.norm(q, axis=-1)
    bad = np.flatnonzero(n.reshape(-1) < 1e-9)
    if bad.size:
        raise field_error(DemonstrationError, f"{field}[{bad[0]}]", q.reshape(-1, 4)[bad[0]].tolist(),
                          "quaternion has zero norm")
    return q / n[..., None]
