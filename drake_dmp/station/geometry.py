"""Plain geometry of the scene shared by the station and the task layer (numpy only, no pydrake).

* :func:`footprint_xy` - the four bottom corners of a box projected on the table (world xy);
  used by the scenario validation (cube on the table, cubes overlapping) and by the tasks'
  "cube in target" check.
* :func:`tilt_deg` - the angle between a body's z axis and world z (0 = upright).
* :func:`polygons_separated` - separating-axis test of two convex polygons (footprints).
"""

from __future__ import annotations

import math

import numpy as np


def rotation_matrix(R) -> np.ndarray:
    """A 3x3 array from a 3x3 array-like, a pydrake ``RotationMatrix`` or a ``RigidTransform``."""
    if hasattr(R, "rotation"):      # RigidTransform
        R = R.rotation()
    if hasattr(R, "matrix"):        # RotationMatrix
        R = R.matrix()
    return np.asarray(R, dtype=float).reshape(3, 3)


def yaw_rotation(yaw_deg: float) -> np.ndarray:
    """Rotation about world z by ``yaw_deg`` degrees."""
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def footprint_xy(p_WC, R_WC, size) -> np.ndarray:
    """The four bottom corners of a box of extents ``size`` centred at ``p_WC`` with orientation
    ``R_WC`` (array, RotationMatrix or RigidTransform), projected on the horizontal plane: (4, 2),
    in the order (-,-), (-,+), (+,-), (+,+) of the body's (x, y).  ``p_WC`` may be 2-D (xy only)."""
    p = np.zeros(3)
    p[: len(p_WC)] = np.asarray(p_WC, dtype=float)[:3]
    hx, hy, hz = 0.5 * np.asarray(size, dtype=float)
    corners = np.array([[sx * hx, sy * hy, -hz] for sx in (-1, 1) for sy in (-1, 1)])
    return (p + corners @ rotation_matrix(R_WC).T)[:, :2]


def tilt_deg(R_WC) -> float:
    """Angle between the body z axis and world z [deg] (0 = upright); ``R_WC`` as in :func:`footprint_xy`."""
    return float(np.degrees(np.arccos(np.clip(rotation_matrix(R_WC)[2, 2], -1.0, 1.0))))


def polygons_separated(a, b) -> bool:
    """True when two convex polygons (vertex arrays, any order around the hull) do not overlap;
    touching counts as separated."""
    a, b = _hull(np.asarray(a, dtype=float)), _hull(np.asarray(b, dtype=float))
    for poly in (a, b):
        for i in range(len(poly)):
            (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % len(poly)]
            n = np.array([y1 - y0, x0 - x1])
            pa, pb = a @ n, b @ n
            if pa.max() <= pb.min() or pb.max() <= pa.min():
                return True
    return False


def _hull(points: np.ndarray) -> np.ndarray:
    """Vertices ordered counter-clockwise around their centroid (for convex point sets)."""
    c = points.mean(axis=0)
    return points[np.argsort(np.arctan2(points[:, 1] - c[1], points[:, 0] - c[0]))]
