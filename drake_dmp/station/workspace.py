"""The measured reachable workspace of each arm (gripper pointing down), for the scenario checks.

Numbers from :mod:`drake_dmp.station.reach` (``python -m drake_dmp.station.reach``): the largest
horizontal distance from the left arm's ``s0`` axis at which the station's IK puts the endpoint,
gripper down, at a point ``REACH_HEIGHTS_BELOW_BASE`` below the base, along the bearings
``REACH_BEARINGS_DEG`` (0 = straight ahead, positive towards +y); 1 cm resolution.  The right
arm is the mirror image (bearing -> -bearing).  Pure Python: no pydrake needed.

The reach hardly depends on the bearing; with the default table (top 0.78 m, base 0.93 m) a cube
on the centre line is reachable up to x ~ 0.81 m, the table's far edge (x = 1.0 m) is not.
"""

from __future__ import annotations

import numpy as np

from . import facts

REACH_BEARINGS_DEG = (-75.0, -60.0, -45.0, -30.0, -15.0, 0.0, 15.0, 30.0, 45.0, 60.0, 75.0)
REACH_HEIGHTS_BELOW_BASE = (0.05, 0.15, 0.25, 0.35)
#: rows: heights below the base; columns: bearings (left arm).
REACH_RADIUS = np.array([
    [0.78, 0.81, 0.81, 0.81, 0.81, 0.81, 0.81, 0.81, 0.81, 0.81, 0.81],
    [0.77, 0.79, 0.79, 0.79, 0.79, 0.79, 0.79, 0.79, 0.79, 0.79, 0.79],
    [0.74, 0.76, 0.76, 0.76, 0.76, 0.76, 0.76, 0.76, 0.76, 0.76, 0.76],
    [0.70, 0.72, 0.72, 0.72, 0.72, 0.72, 0.72, 0.72, 0.72, 0.72, 0.72],
])
REACH_RADIUS.setflags(write=False)


def reach_radius(side: str, bearing_deg: float, height_below_base: float) -> float:
    """Interpolated maximum reach [m] of arm ``side`` (0 outside the tabulated bearings)."""
    b = bearing_deg if side == "left" else -bearing_deg
    bs, hs = np.asarray(REACH_BEARINGS_DEG), np.asarray(REACH_HEIGHTS_BELOW_BASE)
    if not bs[0] <= b <= bs[-1]:
        return 0.0
    h = float(np.clip(height_below_base, hs[0], hs[-1]))
    per_height = [np.interp(b, bs, row) for row in REACH_RADIUS]
    return float(np.interp(h, hs, per_height))


def reach_margin(side: str, xy, z: float, base_height: float) -> float:
    """How far [m] inside (> 0) or outside (< 0) arm ``side``'s measured reach the point is."""
    c = facts.shoulder_xy(side)
    d = np.asarray(xy, dtype=float) - c
    r = float(np.hypot(*d))
    bearing = float(np.degrees(np.arctan2(d[1], d[0])))
    return reach_radius(side, bearing, base_height - z) - r
