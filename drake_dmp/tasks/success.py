"""Measured success checks: pure functions of logged poses and joint states.

A task succeeds when every check below passes; each check returns its measured numbers so that
a failure says *why* (a table row, a JSON field), not just "no".

* cube in target: the centre **and** the whole footprint (the four bottom corners, projected on
  the table) inside the target rectangle; its error is measured from the cube's own slot in the
  area (:func:`drake_dmp.tasks.specs.cube_slots`), the area's centre when none is given;
* upright: the angle between the cube's z axis and the world's z axis below ``max_tilt_deg``
  (10 deg);
* on the table: the centre at resting height (within ``z_tol``) and over the table top;
* joint limits: every logged joint position inside ``[lower, upper]`` (plus a numerical ``tol``);
* contacts: no logged contact between the table and a robot body other than the fingers;
* reach: the endpoint at a grasp-ready pose over a cube (position within ``ReachTolerances.position``, the tool z
  axis pointing down, the fingers' closing direction aligned with a cube face, modulo 90 deg).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..station.geometry import footprint_xy, tilt_deg  # one formula, one place (the station's)
from .geometry import Rect, SceneGeometry

MAX_TILT_DEG = 10.0


@dataclass(frozen=True)
class CubeCheck:
    name: str
    error_xy: float          # distance of the final centre to the cube's slot (m)
    error: float             # 3-D distance of the final centre to the slot on the table (m)
    center_in: bool
    footprint_in: bool
    tilt_deg: float
    on_table: bool
    slot_xy: tuple[float, float] = (math.nan, math.nan)  # where the cube should end (world xy, m)
    center_error_xy: float = math.nan  # distance of the final centre to the target area's centre (m)

    @property
    def ok(self) -> bool:
        return self.center_in and self.footprint_in and self.tilt_deg < MAX_TILT_DEG and self.on_table

    @property
    def failure(self) -> str:
        """Why the cube fails the check, in a few words ("" when it passes)."""
        if self.tilt_deg >= MAX_TILT_DEG:
            return f"tilted {self.tilt_deg:.0f} deg"
        if not self.on_table:
            return "not resting on the table"
        if not self.center_in:
            return f"centre outside, {1000 * self.error_xy:.0f} mm from its slot"
        return "" if self.footprint_in else "footprint over the area's edge"


def check_cube(name: str, p_WC, R_WC, geometry: SceneGeometry, target: Rect | None = None,
               z_tol: float = 0.005, slot_xy=None) -> CubeCheck:
    """Check one cube's final pose against the target area and the table; its error from ``slot_xy``
    (default: the target area's centre)."""
    target = target or geometry.target
    p = np.asarray(p_WC, dtype=float)
    slot = np.asarray(target.center_xy if slot_xy is None else slot_xy, dtype=float)
    goal = np.array([*slot, geometry.cube_center_z])
    tilt = tilt_deg(R_WC)
    # A tilted cube rests higher on an edge; "on the table" is judged for an upright cube only.
    on_table = bool(abs(p[2] - geometry.cube_center_z) <= z_tol and geometry.table.contains(p[:2]))
    return CubeCheck(
        name=name,
        error_xy=float(np.linalg.norm(p[:2] - goal[:2])),
        error=float(np.linalg.norm(p - goal)),
        center_in=bool(target.contains(p[:2])),
        footprint_in=bool(np.all(target.contains(footprint_xy(p, R_WC, geometry.cube_size)))),
        tilt_deg=tilt,
        on_table=on_table,
        slot_xy=(float(slot[0]), float(slot[1])),
        center_error_xy=float(np.linalg.norm(p[:2] - np.asarray(target.center_xy, dtype=float))),
    )


@dataclass(frozen=True)
class LimitCheck:
    ok: bool
    worst_joint: str
    worst_violation: float   # rad (or m), > 0 when outside


def check_joint_limits(q_log, lower, upper, names=None, tol: float = 1e-3) -> LimitCheck:
    """Every row of ``q_log`` (T, n) inside ``[lower - tol, upper + tol]``."""
    q = np.atleast_2d(np.asarray(q_log, dtype=float))
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    viol = np.maximum(lower - q, q - upper).max(axis=0)
    j = int(np.argmax(viol))
    names = list(names) if names is not None else [f"q{i}" for i in range(q.shape[1])]
    return LimitCheck(ok=bool(viol[j] <= tol), worst_joint=names[j], worst_violation=float(viol[j]))


def forbidden_contacts(pairs, robot_bodies, allowed_bodies, table_bodies) -> list[tuple[str, str]]:
    """The logged contact pairs ``(body_a, body_b)`` between the table and a non-allowed robot body.

    ``allowed_bodies`` are the fingers (and whatever else may touch the table, e.g. the cubes).
    """
    robot = set(robot_bodies) - set(allowed_bodies)
    table = set(table_bodies)
    bad = []
    for a, b in pairs:
        if (a in table and b in robot) or (b in table and a in robot):
            bad.append((a, b))
    return sorted(set(bad))


@dataclass(frozen=True)
class ReachCheck:
    ok: bool
    position_error: float     # m, endpoint to the grasp-ready point
    pointing_error_deg: float # angle between the tool z axis and world -z
    yaw_error_deg: float      # fingers' closing axis vs the nearest cube face normal
    cube_moved: float         # m, how far the cube was pushed while reaching


def grasp_ready_point(p_WC, geometry: SceneGeometry, height: float) -> np.ndarray:
    """Where the endpoint should be to grasp cube C: ``height`` above the cube's centre."""
    return np.asarray(p_WC, dtype=float) + np.array([0.0, 0.0, height])


@dataclass(frozen=True)
class ReachTolerances:
    """Grasp-ready: position within ``position`` [m], tool axis and fingers within ``angle_deg``,
    the cube pushed by at most ``cube_moved`` [m]."""

    position: float = 0.015
    angle_deg: float = 10.0
    cube_moved: float = 0.01


def check_reach(X_WE_final, p_WC0, yaw_C, p_WC_final, geometry: SceneGeometry, height: float,
                tol: ReachTolerances = ReachTolerances()) -> ReachCheck:
    """The endpoint pose ``X_WE_final`` (4x4) is grasp-ready at the cube (thesis 3.2.1)."""
    X = np.asarray(X_WE_final, dtype=float)
    p, R = X[:3, 3], X[:3, :3]
    err = float(np.linalg.norm(p - grasp_ready_point(p_WC0, geometry, height)))
    pointing = float(np.degrees(np.arccos(np.clip(-R[2, 2], -1.0, 1.0))))
    # closing direction of a parallel gripper = tool y axis; compare its heading with the cube's
    # face normals, which repeat every 90 deg.
    heading = np.arctan2(R[1, 1], R[0, 1])
    d = (heading - yaw_C) % (np.pi / 2)
    yaw_err = float(np.degrees(min(d, np.pi / 2 - d)))
    moved = float(np.linalg.norm(np.asarray(p_WC_final)[:2] - np.asarray(p_WC0)[:2]))
    ok = err <= tol.position and pointing <= tol.angle_deg and yaw_err <= tol.angle_deg and moved <= tol.cube_moved
    return ReachCheck(ok=bool(ok), position_error=err, pointing_error_deg=pointing,
                      yaw_error_deg=yaw_err, cube_moved=moved)


def as_dict(check) -> dict:
    """A check as a plain dict (for JSON), with its ``ok`` flag."""
    d = asdict(check)
    d["ok"] = bool(check.ok)
    return d
