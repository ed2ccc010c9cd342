"""Meshcat camera framed on the task: the table's workspace, the cubes, the target area and the hands.

Meshcat's default camera looks at the world origin from about 3 m away, so the station fills a
small part of the picture and a cube is a few pixels.  :func:`frame_station` places the camera
(``Meshcat.SetCameraPose``, Drake's z-up world frame) so that the points that matter fit the
view of Meshcat's perspective camera with a margin, seen from in front of the robot, above the
table and towards the active arm.  Live sessions (teleop, simulate) and the HTML replays both get
it: ``StaticHtml()`` keeps the camera pose.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError, field_error

FOV_DEG = 75.0  # vertical field of view of Meshcat's perspective camera (three.js PerspectiveCamera)
ASPECT = 1280 / 800  # width / height the framing is computed for (a typical browser window)
MARGIN = 1.15  # the framed points fill at most 1 / MARGIN of the view's half-extent
HAND_REACH = 0.12  # half-size of the box around a hand that the view keeps (the gripper, the wrist) [m]
#: Direction from the framed points to the camera, per arm: in front of Baxter (+x), raised, and
#: turned towards the side of the arm (left arm: +y).
VIEW_DIRECTION = {None: (1.0, 0.0, 1.4), "left": (1.0, 0.25, 1.4), "right": (1.0, -0.25, 1.4)}


def camera_pose_for(points, direction, fov_deg: float = FOV_DEG, aspect: float = ASPECT,
                    margin: float = MARGIN) -> tuple[np.ndarray, np.ndarray]:
    """``(p_WC, p_WT)``: the camera position and view target that fit ``points`` (N, 3) in the view.

    The target is the centre of the points' bounding box; the camera lies along ``direction``
    from it, as close as the field of view ``fov_deg`` (vertical) and ``aspect`` allow with every
    point inside ``1 / margin`` of the view's half-extent (z-up, as ``Meshcat.SetCameraPose``).
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    d = np.asarray(direction, dtype=float)
    if not (p.size and np.all(np.isfinite(p)) and np.all(np.isfinite(d)) and np.linalg.norm(d[:2]) > 0):
        raise field_error(ParameterError, "direction", tuple(d), "needs finite points and a non-vertical direction")
    d = d / np.linalg.norm(d)
    target = 0.5 * (p.min(axis=0) + p.max(axis=0))
    forward = -d
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    tan_v = np.tan(np.radians(fov_deg) / 2.0) / margin
    tan_h = tan_v * aspect

    def fits(r: float) -> bool:
        v = p - (target + r * d)
        depth = v @ forward
        return bool(np.all(depth > 1e-3) and np.all(np.abs(v @ right) <= depth * tan_h)
                    and np.all(np.abs(v @ up) <= depth * tan_v))

    near, far = 0.0, 1.0
    while not fits(far):
        near, far = far, 2.0 * far
        if far > 1e3:
            raise field_error(ParameterError, "points", p.shape, "cannot be framed (spread over more than 1 km)")
    for _ in range(40):
        mid = 0.5 * (near + far)
        near, far = (near, mid) if fits(mid) else (mid, far)
    return target + far * d, target


def task_points(scenario, hands=()) -> np.ndarray:
    """The points a view of ``scenario`` must show: the table top's corners, its cubes, its target
    area and a box of half-size ``HAND_REACH`` around each of ``hands`` (e.g. the endpoints)."""
    table = scenario.table
    top = float(table.height)
    (cx, cy), (sx, sy) = table.xy, table.size
    pts = [(cx + ax * sx / 2.0, cy + ay * sy / 2.0, top) for ax in (-1.0, 1.0) for ay in (-1.0, 1.0)]
    for cube in scenario.cubes:
        pts.append((*cube.xy, top + float(cube.size[2])))
    if scenario.target_area is not None:
        (tx, ty), (wx, wy) = scenario.target_area.xy, scenario.target_area.size
        pts += [(tx + ax * wx / 2.0, ty + ay * wy / 2.0, top) for ax in (-1.0, 1.0) for ay in (-1.0, 1.0)]
    corners = HAND_REACH * np.array([(ax, ay, az) for ax in (-1, 1) for ay in (-1, 1) for az in (-1, 1)])
    pts += [tuple(np.asarray(h, dtype=float) + c) for h in hands for c in corners]
    return np.array(pts, dtype=float)


def frame_station(meshcat, station, side: str | None = None) -> tuple[np.ndarray, np.ndarray] | None:
    """Point ``meshcat``'s camera at ``station``'s task: table, cubes, target area and the hand of
    ``side`` (default: every active arm), seen from that arm's side.

    Parameters
    ----------
    meshcat : pydrake.geometry.Meshcat or None
        The live or recording Meshcat (``None``: nothing to do).
    station : Station
        The station built by :func:`drake_dmp.station.builder.add_station`.
    side : str or None
        ``"left"``, ``"right"`` or ``None`` (all active arms, seen from the front).

    Returns
    -------
    tuple of numpy.ndarray or None
        ``(p_WC, p_WT)``, the camera position and its view target in the world frame.
    """
    if meshcat is None:
        return None
    p_WC, p_WT = station_view(station, side)
    meshcat.SetCameraPose(p_WC, p_WT)
    return p_WC, p_WT


def station_view(station, side: str | None = None, fov_deg: float = FOV_DEG,
                 aspect: float = ASPECT) -> tuple[np.ndarray, np.ndarray]:
    """``(p_WC, p_WT)`` of a camera with vertical field of view ``fov_deg`` and ``aspect`` framing
    ``station``'s table, cubes, target area and the hand of ``side`` (see :func:`frame_station`)."""
    if side not in VIEW_DIRECTION:
        raise field_error(ParameterError, "side", side, f"must be one of {tuple(VIEW_DIRECTION)}")
    arms = station.active_arms if side is None else (side,)
    hands = [station.initial_endpoint_pose(arm).translation() for arm in arms]
    direction = VIEW_DIRECTION[side if side is not None or len(arms) != 1 else arms[0]]
    return camera_pose_for(task_points(station.scenario, hands), direction, fov_deg, aspect)


def project(points, p_WC, p_WT, width: int, height: int, fov_deg: float = FOV_DEG) -> np.ndarray:
    """Pixel coordinates ``(N, 2)`` (column, row from the top left) of world ``points`` (N, 3) in a
    ``width`` x ``height`` picture of the camera at ``p_WC`` looking at ``p_WT`` (z up)."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    forward = np.asarray(p_WT, dtype=float) - np.asarray(p_WC, dtype=float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    v = p - np.asarray(p_WC, dtype=float)
    depth = v @ forward
    tan_v = np.tan(np.radians(fov_deg) / 2.0)
    x = (v @ right) / (depth * tan_v * width / height)
    y = (v @ up) / (depth * tan_v)
    return np.stack([(1.0 + x) * width / 2.0, (1.0 - y) * height / 2.0], axis=1)
