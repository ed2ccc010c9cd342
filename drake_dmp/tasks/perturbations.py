"""Perturbation sets of the generalisation experiments (thesis 3.2.3).

A *set* draws one :class:`Perturbation` per seed (``numpy.random.default_rng(seed)``, so the same
seed gives the same case):

``nominal``
    the demonstrated scene and start: the thesis's replay (3.2.1, 3.2.2).
``corners`` (reach)
    the cube at one of the four corners of the reachable workspace on the table (figure 3.30);
    seed ``k`` takes corner ``k mod 4``; the set has no randomness, so a sweep runs seeds 0-3
    (:data:`FIXED_CASES`) whatever its ``--seeds``.
``start``
    the initial endpoint pose perturbed by up to 50 % of the cube's size along each axis and 5 deg
    about each Euler angle (thesis 3.2.3, last paragraph); the push tasks run it as the sequenced
    segment DMPs, the first from the perturbed start (``execution.runs_sequenced``);
``start30``
    the same with up to 30 deg for the Euler components that barely change in the demonstration
    (ibid.).  A start is executed from the configuration the arm reaches it in from the initial
    one by a continuous motion; one it cannot reach that way is reported by execute as
    infeasible, not as a DMP failure (from the shipped scenes' ``ready`` pose every start of the
    set is reached; ``tests/tasks/test_start_poses.py``).
``placement``
    cubes and target where the demonstration never put them (beyond the thesis; a pushed cube's
    straight-leg ways to the target clear of the other cubes, as in the demonstration), executed by
    sequenced DMPs with goals relative to cube and target (Nemec & Ude 2012) and roto-dilation
    scaling (Ginesi et al. 2019).
``moving`` (reach, push-one, pick-place)
    during the run, at a drawn fraction :data:`MOVE_WINDOW` of the motion (per task), the cube
    (reach) or the target area moves by :data:`MOVE_DISTANCE` in a random direction, staying on the
    workspace, clear of the other cubes and (push-one) keeping the push plan's legs and their
    directions; the DMP's goal input follows it (:mod:`.moving`).
``obstacle`` (reach, push-one, pick-place)
    a box 5-8 cm wide and 10-20 cm tall standing on the table where the demonstrated path passes
    through it (a point of the path's free travel, lower than the box), clear of the cubes, the
    cubes' way to the target and the target area; the demonstration never saw it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, field_error
from .geometry import Rect, SceneGeometry
from .specs import PUSHER_HALF, SHOULDER_XY, Tool, spec, task_cubes, task_waypoints

SETS = ("nominal", "corners", "start", "start30", "placement", "moving", "obstacle")
TASK_SETS = {
    "reach": ("nominal", "corners", "start", "start30", "moving", "obstacle"),
    "push-one": ("nominal", "start", "start30", "placement", "moving", "obstacle"),
    "push-two": ("nominal", "start", "start30", "placement"),
    "pick-place": ("nominal", "start", "start30", "placement", "moving", "obstacle"),
}
#: Sets without randomness and their number of distinct cases (seeds ``0 .. n-1``).
FIXED_CASES = {"corners": 4}
#: An Euler component whose demonstrated range is below this "barely changes" (3.2.3): above the
#: operator's tremor in roll and pitch (5-9 deg), below a push's turn in yaw (45-95 deg).
BARELY_CHANGES_DEG = 15.0
#: When the ``moving`` set moves the cube or target, per task: a fraction of the motion's duration
#: while the part of the motion that depends on it is still ahead (reach: before the tool is above
#: the cube; push-one: before the first push has passed a goal moved towards it; pick-place: up to
#: the first half of the carry); later, following the goal cannot mend it (decisions: "When and
#: how far the moving set moves things").
MOVE_WINDOW = {"reach": (0.25, 0.5), "push-one": (0.2, 0.3), "pick-place": (0.3, 0.6)}
#: How far [m] it moves: from where a static goal already fails (the target area is 12 cm wide) to 10 cm.
MOVE_DISTANCE = (0.05, 0.10)


@dataclass(frozen=True)
class Perturbation:
    set: str = "nominal"
    seed: int = 0
    start_offset: tuple[float, ...] = (0.0,) * 6   # dx, dy, dz [m], droll, dpitch, dyaw [rad]
    cubes_xy: tuple[tuple[float, float], ...] = ()
    target_xy: tuple[float, float] | None = None
    notes: dict = field(default_factory=dict)
    #: ``(fraction of the motion's duration, dx, dy)``: the cube (reach) or the target area moves
    #: by ``(dx, dy)`` [m] at that time of the run (the ``moving`` set); None: nothing moves.
    move: tuple[float, float, float] | None = None
    #: Boxes ``(x, y, sx, sy, sz)`` [m] standing on the table (added to the scenario's obstacles).
    obstacles: tuple[tuple[float, ...], ...] = ()

    @property
    def moves_scene(self) -> bool:
        return bool(self.cubes_xy) or self.target_xy is not None


#: Farthest world x [m] of the tasks' workspace (the arm reaches the table gripper-down to ~0.8 m).
REACH_X = 0.78


def workspace(geometry: SceneGeometry, margin: float = 0.08) -> Rect:
    """The part of the table the tasks use: the table top less ``margin``, within the arm's reach."""
    (cx, cy), (hx, hy) = geometry.table.center_xy, geometry.table.half_xy
    x0, x1 = cx - hx + margin, min(cx + hx - margin, REACH_X)
    return Rect((0.5 * (x0 + x1), cy), (0.5 * (x1 - x0), hy - margin))


def corners(geometry: SceneGeometry, side: float = 1.0, inset: float = 0.05) -> list[tuple[float, float]]:
    """Four corners of the workspace on one arm's side (``side`` = +1 left, -1 right), near first."""
    ws = workspace(geometry)
    cx, cy = ws.center_xy
    hx, hy = ws.half_xy
    near, far = cx - hx + inset, cx + hx - inset
    inner, outer = cy + side * inset, cy + side * (hy - inset)
    return [(near, inner), (far, inner), (far, outer), (near, outer)]


def _start_offset(rng, geometry: SceneGeometry, euler_range_deg, wide: bool) -> tuple[float, ...]:
    size = np.asarray(geometry.cube_size)
    dp = rng.uniform(-0.5, 0.5, 3) * size
    limit = np.where(np.asarray(euler_range_deg) < BARELY_CHANGES_DEG, 30.0 if wide else 5.0, 5.0)
    # roll, pitch, yaw order of the CLI (--start-offset DX,DY,DZ,DROLL,DPITCH,DYAW)
    dr = np.radians(rng.uniform(-1.0, 1.0, 3) * limit)
    return tuple(float(v) for v in np.concatenate([dp, dr]))


def _free_spot(rng, region: Rect, avoid: list[np.ndarray], clearance: float, tries: int = 200, ok=None):
    for _ in range(tries):
        xy = np.array(region.center_xy) + rng.uniform(-1, 1, 2) * np.array(region.half_xy)
        if all(np.linalg.norm(xy - a) >= clearance for a in avoid) and (ok is None or ok(xy)):
            return xy
    raise field_error(ParameterError, "placement", region, "no free spot found")


#: The ``obstacle`` set's box: width range and height range [m].
OBSTACLE_WIDTH = (0.05, 0.08)
OBSTACLE_HEIGHT = (0.10, 0.20)
#: The box's footprint stays this far from the cubes' [m] (room for the open gripper beside a cube) ...
OBSTACLE_MARGIN = 0.05
#: ... and this far from the cubes' ways to the target and from the target area [m].
WAY_MARGIN = 0.02
#: The path passes at least this far below the box's top [m] (the finger tips reach 3.5 mm below it).
OBSTACLE_DEPTH = 0.01
#: Segment labels of a demonstration's free travel (no cube in the hand or at the fingers).
TRAVEL_LABELS = ("above", "carry")


def travel_path(demo, segments=None) -> np.ndarray:
    """``(n, 3)`` positions of the demonstration's free travel: its segments labelled
    :data:`TRAVEL_LABELS` (``above``, ``above 0`` ..., ``carry``), or all of it without segments."""
    p = np.asarray(demo.positions, dtype=float)
    if not segments:
        return p
    t, t0, keep = np.asarray(demo.t, dtype=float), float(demo.t[0]), np.zeros(len(p), dtype=bool)
    for seg in segments:
        if seg.label.split()[0] in TRAVEL_LABELS:
            keep |= (t >= t0) & (t <= seg.t_end)
        t0 = seg.t_end
    return p[keep]


def _segment_distance(points, a, b) -> np.ndarray:
    """Distances of ``points`` (n, 2) to the segment ``a``-``b``."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ab = b - a
    s = np.clip((points - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    return np.linalg.norm(points - (a + s[:, None] * ab), axis=1)


def _ways_distance(points, c, goal) -> np.ndarray:
    """Distances of ``points`` (n, 2) to the two straight-leg ways (along x then y, or y then x)
    of a cube pushed from ``c`` to ``goal``."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.min([np.minimum(_segment_distance(points, c, corner), _segment_distance(points, corner, goal))
                   for corner in ((goal[0], c[1]), (c[0], goal[1]))], axis=0)


#: Box sizes tried (each drawn from :data:`OBSTACLE_WIDTH`) before a scene counts as having no spot.
SIZE_TRIES = 20


def _obstacle(rng, task: str, geometry: SceneGeometry, path) -> tuple[float, ...]:
    """A box ``(x, y, sx, sy, sz)`` centred under a point of ``path`` lower than its top, clear of
    the cubes, of the path's start, of the target area and, for the tasks that push cubes, of the
    cubes' straight-leg ways to the target (a carried cube passes over the box: that is the test);
    its height is drawn above the chosen point's.  A drawn size that fits nowhere is drawn again
    (up to :data:`SIZE_TRIES` times)."""
    p = np.asarray(path, dtype=float).reshape(-1, 3)
    xy, height = p[:, :2], p[:, 2] - geometry.table_top_z
    for _ in range(SIZE_TRIES):
        sx, sy = rng.uniform(*OBSTACLE_WIDTH, 2)
        ok = _box_spots(task, geometry, xy, height, sx, sy)
        if ok.any():
            break
    else:
        raise field_error(ParameterError, "obstacle", task,
                          "the demonstrated path passes nowhere low enough and clear of cubes and target")
    i = rng.choice(np.flatnonzero(ok))
    h = rng.uniform(max(OBSTACLE_HEIGHT[0], height[i] + OBSTACLE_DEPTH), OBSTACLE_HEIGHT[1])
    return (float(xy[i, 0]), float(xy[i, 1]), float(sx), float(sy), float(h))


def _box_spots(task: str, geometry: SceneGeometry, xy, height, sx: float, sy: float) -> np.ndarray:
    """Which of the path's points ``xy`` (at ``height`` over the table) an ``sx`` x ``sy`` box may stand under."""
    ok = height < OBSTACLE_HEIGHT[1] - OBSTACLE_DEPTH
    ok &= workspace(geometry, margin=0.5 * max(sx, sy)).contains(xy)
    half = 0.5 * np.hypot(sx, sy) + 0.5 * np.hypot(*geometry.cube_size[:2])
    for k in range(len(geometry.cubes_xy)):
        ok &= np.linalg.norm(xy - geometry.cube_p(k)[:2], axis=1) >= half + OBSTACLE_MARGIN
    # nor under the start (the path's first point): the tool would begin inside or on the box
    ok &= np.linalg.norm(xy - xy[0], axis=1) >= 0.5 * np.hypot(sx, sy) + OBSTACLE_MARGIN
    reach = half + WAY_MARGIN
    if task != "reach":
        goal = np.asarray(geometry.target.center_xy)
        for k in task_cubes(task, geometry) if not spec(task).uses_gripper else ():
            ok &= _ways_distance(xy, geometry.cube_p(k)[:2], goal) >= reach
        outside = np.maximum(np.abs(xy - goal) - np.asarray(geometry.target.half_xy), 0.0)
        ok &= np.linalg.norm(outside, axis=1) >= 0.5 * np.hypot(sx, sy) + WAY_MARGIN
    return ok


def draw(set_name: str, task: str, seed: int, geometry: SceneGeometry,
         euler_range_deg=(0.0, 0.0, 0.0), side: float = -1.0, path=None) -> Perturbation:
    """The perturbation of ``set_name`` for ``task`` and ``seed``.

    ``euler_range_deg`` is the demonstration's range of (roll, pitch, yaw) in degrees (decides the
    5 or 30 deg bound of the ``start`` set); ``side`` is the active arm's side (+1 left, -1 right);
    ``path`` the demonstration's free travel (:func:`travel_path`, for the ``obstacle`` set).
    """
    if set_name not in SETS:
        raise field_error(ParameterError, "set", set_name, f"must be one of {SETS}")
    if set_name not in TASK_SETS[spec(task).name]:
        raise field_error(ParameterError, "set", set_name, f"does not apply to {task}; use {TASK_SETS[task]}")
    rng = np.random.default_rng([seed, SETS.index(set_name)])
    if set_name == "nominal":
        return Perturbation("nominal", seed)
    if set_name == "corners":
        k = seed % 4
        return Perturbation("corners", seed, cubes_xy=(corners(geometry, side)[k],), notes={"corner": k + 1})
    if set_name == "obstacle":
        if path is None:
            raise field_error(ParameterError, "path", None, "the obstacle set needs the demonstrated path")
        return Perturbation("obstacle", seed, obstacles=(_obstacle(rng, task, geometry, path),))
    if set_name in ("start", "start30"):
        return Perturbation(set_name, seed,
                            start_offset=_start_offset(rng, geometry, euler_range_deg, set_name == "start30"))
    if set_name == "moving":
        return _moving(rng, task, seed, geometry, side)
    # placement: the target and the cubes somewhere new on the arm's half of the workspace
    half = _arm_half(geometry, side)
    t_region = _target_region(geometry, half)
    target = _free_spot(rng, t_region, [], 0.0)
    n = spec(task).n_cubes
    cubes: list[np.ndarray] = []
    clearance = _target_clearance(geometry)
    # a pushed cube's straight-leg ways to the target pass clear of the other cubes (as the
    # demonstrated scene's do): the script pushes along them and does not go round
    gap = float(np.hypot(*geometry.cube_size[:2])) + WAY_MARGIN
    pushed = not spec(task).uses_gripper

    def ways_clear(xy):
        return not pushed or all(_ways_distance(xy, c, target)[0] >= gap and _ways_distance(c, xy, target)[0] >= gap
                                 for c in cubes)

    for _ in range(n):
        cubes.append(_free_spot(rng, half, [target] + cubes, clearance if not cubes else CUBE_CLEARANCE,
                                ok=ways_clear))
    return Perturbation("placement", seed, cubes_xy=tuple((float(x), float(y)) for x, y in cubes),
                        target_xy=(float(target[0]), float(target[1])))


def _arm_half(geometry: SceneGeometry, side: float) -> Rect:
    """The half of the workspace on the active arm's side."""
    ws = workspace(geometry)
    return Rect((ws.center_xy[0], ws.center_xy[1] + side * 0.5 * ws.half_xy[1]),
                (ws.half_xy[0], 0.5 * ws.half_xy[1]))


def _target_region(geometry: SceneGeometry, region: Rect) -> Rect:
    """Where the target area's centre may go for the whole area to lie in ``region``."""
    t_half = np.array(geometry.target.half_xy)
    return Rect(region.center_xy, tuple(np.maximum(np.array(region.half_xy) - t_half, 0.01)))


def _target_clearance(geometry: SceneGeometry) -> float:
    """Smallest distance [m] from the target area's centre to a cube that is not pushed into it."""
    return float(np.linalg.norm(geometry.target.half_xy)) + 0.06


def _spanning(region: Rect, xy) -> Rect:
    """The smallest rectangle holding ``region`` and the point ``xy``."""
    c, h = np.array(region.center_xy), np.array(region.half_xy)
    lo, hi = np.minimum(c - h, xy), np.maximum(c + h, xy)
    return Rect(tuple(0.5 * (lo + hi)), tuple(0.5 * (hi - lo)))


#: Smallest distance [m] between two cube centres placed by a set.
CUBE_CLEARANCE = 0.08


def _moving(rng, task: str, seed: int, geometry: SceneGeometry, side: float) -> Perturbation:
    """The ``moving`` case of ``task``: when and by how much the cube or the target area moves."""
    fraction = float(rng.uniform(*MOVE_WINDOW[task]))
    moved = task_cubes(task, geometry)
    others = [np.array(xy) for i, xy in enumerate(geometry.cubes_xy) if i not in moved]
    half = _arm_half(geometry, side)
    if task == "reach":
        origin, region, clearance = np.array(geometry.cubes_xy[moved[0]]), half, CUBE_CLEARANCE
    else:
        origin, region = np.array(geometry.target.center_xy), _target_region(geometry, half)
        clearance = _target_clearance(geometry)
    region = _spanning(region, origin)  # the demonstrated placement may lie beyond the workspace
    arm = "left" if side > 0 else "right"
    tool = Tool(pusher_half=PUSHER_HALF[arm], shoulder_xy=SHOULDER_XY[arm])
    for _ in range(200):
        angle = rng.uniform(-np.pi, np.pi)
        d = rng.uniform(*MOVE_DISTANCE) * np.array([np.cos(angle), np.sin(angle)])
        xy = origin + d
        if not region.contains(xy) or any(np.linalg.norm(xy - a) < clearance for a in others):
            continue
        if task != "reach" and not same_plan(task, geometry, geometry.with_target(xy), tool):
            continue
        return Perturbation("moving", seed, move=(fraction, float(d[0]), float(d[1])),
                            notes={"moves": "cube" if task == "reach" else "target"})
    raise field_error(ParameterError, "moving", seed, f"no move of the {task} scene keeps it feasible")


def same_plan(task: str, before: SceneGeometry, after: SceneGeometry, tool: Tool) -> bool:
    """Whether ``task``'s waypoints in scene ``after`` are those of ``before`` moved, not re-planned:
    the same waypoints, and no step between two of them reversed (a push from the other side)."""
    a, b = task_waypoints(task, before, tool), task_waypoints(task, after, tool)
    if [w.label for w in a] != [w.label for w in b]:
        return False
    da, db = np.diff([w.p for w in a], axis=0), np.diff([w.p for w in b], axis=0)
    return all(float(x @ y) > 0.0 for x, y in zip(da, db) if min(np.linalg.norm(x), np.linalg.norm(y)) > 1e-3)
