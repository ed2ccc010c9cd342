"""The thesis's Baxter tasks (3.2) as waypoint scripts for the scripted operator.

Each task turns the scene geometry and the arm's start pose into the waypoints an operator would
steer through, split into named *segments* (approach, push, retreat ...).  The whole list is one
demonstration, learned as one DMP as the thesis does ("we regard a complex trajectory as an
independent trajectory", 3.2.2); the segment boundaries are kept so that the sequenced execution
(Nemec & Ude 2012) can re-target each segment relative to the cube and the target.

Hyperparameters are the thesis's (3.2.1, 3.2.2): ``N_bfs`` basis functions per position
dimension and ``N_dbfs`` for the orientation DMP.  pick-place is the thesis's future work; it uses
the push-one numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from pydrake.math import RollPitchYaw

from ..dmp.rotations import wrap_angle
from ..errors import ParameterError, field_error
from ..station.geometry import footprint_xy, polygons_separated, yaw_rotation
from .geometry import SceneGeometry
from .operator import Waypoint

TASK_NAMES = ("reach", "push-one", "push-two", "pick-place")


@dataclass(frozen=True)
class TaskSpec:
    name: str
    n_cubes: int
    n_basis: int            # N_bfs
    rotation_basis: int     # N_dbfs
    uses_gripper: bool = False


SPECS = {
    "reach": TaskSpec("reach", 1, 50, 50),
    "push-one": TaskSpec("push-one", 1, 50, 200),
    "push-two": TaskSpec("push-two", 2, 500, 200),
    "pick-place": TaskSpec("pick-place", 1, 50, 200, uses_gripper=True),
}


#: The task DMPs keep the thesis's LWR (2.28), not the library default's global regression: the
#: global fit follows the operator's tremor (decisions: "Task DMPs fit by LWR").
REGRESSION = "lwr"


def spec(name: str) -> TaskSpec:
    if name not in SPECS:
        raise field_error(ParameterError, "task", name, f"must be one of {TASK_NAMES}")
    return SPECS[name]


#: How far the finger tips reach along tool x (our model: paddle tips 42 mm long on the left hand,
#: half-round tips of radius 8 mm on the right).
PUSHER_HALF = {"left": 0.021, "right": 0.008}
#: How close the operator brings the hand to the end of a push (m): the cube stops where the
#: hand stops, and the next leg is planned from there (decisions: "Pushes end within 1 mm").
PUSH_TOL = 0.001
#: How far the tool's footprint stays from the other cubes where it comes down behind a cube (m),
#: and how far behind the cube's face it may come down to keep it (decisions: "push-two's descent
#: beside the other cube").
DESCENT_MARGIN = 0.02
MAX_BEHIND = 0.08
#: World xy of each arm's s1 axis in the neutral pose (facts sheet, FK).
SHOULDER_XY = {"left": (0.064, 0.259), "right": (0.064, -0.259)}


@dataclass(frozen=True)
class Tool:
    """Where the gripper's working parts are relative to the endpoint frame E (metres).

    ``tip_depth``: how far the finger tips reach beyond E along the tool z axis;
    ``pusher_half``: half the thickness of the closed fingers along the push direction;
    ``grasp_depth``: how far above the cube centre E sits when the fingers straddle the cube.
    """

    tip_depth: float = 0.0035       # Baxter's extended fingers: tips 3.5 mm past the endpoint
    pusher_half: float = PUSHER_HALF["left"]  # the finger tips reach +-21 mm along tool x
    finger_span: float = 0.0225     # the closed fingers' bars: outer faces +-22.5 mm along tool y
    grasp_depth: float = -0.012     # endpoint 12 mm below the cube centre: tips 6 mm above the table
    floor_clearance: float = 0.007  # finger tips above the table while pushing
    open_width: float = 0.057
    closed_width: float = 0.0
    preferred_yaw: float = 0.75 * np.pi  # heading of tool x at the start (right arm, ready pose)
    shoulder_xy: tuple[float, float] = SHOULDER_XY["right"]  # the pushing arm's s1 axis
    #: the hand above the fingers (``models/baxter/baxter.urdf``: the gripper base's collision box,
    #: its lower face 107 mm above the endpoint along the tool axis, and the wrist's cylinder, radius
    #: 56.5 mm, from 132 mm): the radius of the disc round the tool axis that covers both, and the
    #: height of that lower face
    hand_radius: float = 0.0654
    hand_height: float = 0.107
    #: the endpoint's start position; with one, the script first rises straight up from it to its
    #: first waypoint's height, pointing down at ``preferred_yaw`` (a start lower than the travel
    #: clears what stands beside it before the tool turns and travels)
    start: tuple[float, float, float] | None = None


def tool_down(yaw: float) -> np.ndarray:
    """``R_WE`` of a tool pointing straight down (E's z = -W's z), its x axis at heading ``yaw``."""
    return RollPitchYaw(np.pi, 0.0, yaw).ToRotationMatrix().matrix()


def _wp(p, R, **kw) -> Waypoint:
    return Waypoint(tuple(float(v) for v in p), tuple(tuple(float(v) for v in row) for row in R), **kw)


def reach_waypoints(geometry: SceneGeometry, tool: Tool, cube: int = 0) -> list[Waypoint]:
    """Go above the cube (10 cm, or over every obstacle: :func:`over_obstacles`), then down to the
    grasp-ready pose (thesis 3.2.1)."""
    p_C = geometry.cube_p(cube)
    # the open jaw (57 mm) fits either side of the cube: take the heading that turns the wrist least
    yaw = geometry.cubes_yaw[cube]
    yaw = min((yaw + k * np.pi / 2 for k in range(4)),
              key=lambda a: abs(wrap_angle(a - tool.preferred_yaw)))
    R = tool_down(float(yaw))
    ready = p_C + np.array([0, 0, tool.grasp_depth])
    return [_wp(ready + [0, 0, max(0.10, over_obstacles(geometry, ready[2]))], R, label="above"),
            _wp(ready, R, careful=True, label="ready")]


def push_waypoints(geometry: SceneGeometry, tool: Tool, cube: int, goal_xy,
                   clearance: float = 0.03, lift: float = 0.10, min_leg: float = 0.005,
                   others=(), margin: float = DESCENT_MARGIN, order=None) -> list[Waypoint]:
    """Push cube ``cube`` until its centre is at ``goal_xy``, in straight legs along its face normals.

    A push against a face is stable, a push across a corner spins the box, so the displacement
    is split into a leg along the cube's x axis and one along its y axis.  For each leg the tool
    comes down behind the cube (on the side away from the goal) with the finger tips just above
    the table, pushes, backs off and lifts (by ``lift``, or over every obstacle of ``geometry``:
    :func:`over_obstacles`).  It comes down ``clearance`` behind the cube, farther
    back (by steps of 5 mm, up to :data:`MAX_BEHIND`) where that keeps the tool's footprint at
    least ``margin`` from each of ``others``, the ``(xy, yaw)`` of the cubes standing on the table
    meanwhile (decisions: "push-two's descent beside the other cube").

    ``order`` is the legs' order, ``(0, 1)`` (x first) or ``(1, 0)``; by default the one that
    keeps the arm nearest to its shoulder, unless an obstacle of ``geometry`` taller than the
    hand's lower end stands within :data:`HAND_MARGIN` of the hand's footprint where the tool
    works low (comes down, pushes, backs off) and the other order leaves the hand more room
    (decisions: "Among obstacles the push script orders its legs to keep the hand clear
    and travels over them").
    """
    p_C = geometry.cube_p(cube)
    yaw = geometry.cubes_yaw[cube]
    axes = np.array([[np.cos(yaw), np.sin(yaw)], [-np.sin(yaw), np.cos(yaw)]])
    delta = np.asarray(goal_xy, dtype=float) - p_C[:2]
    if np.linalg.norm(delta) < min_leg:
        raise field_error(ParameterError, "goal_xy", tuple(goal_xy), "coincides with the cube")
    z_push = geometry.table_top_z + tool.floor_clearance + tool.tip_depth
    lengths = [float(delta @ axes[k]) for k in (0, 1)]
    lift = max(lift, over_obstacles(geometry, z_push))

    def legs(order):
        out: list[Waypoint] = []
        xy = p_C[:2].copy()
        for k in order:
            length = lengths[k]
            if abs(length) < min_leg:
                continue
            d = (1.0 if length >= 0 else -1.0) * axes[k]  # a zero-length leg (min_leg=0) keeps a direction
            half = 0.5 * geometry.cube_size[k]
            # the two finger tips lead along tool x (they reach past the finger bars), a two-point
            # pusher: tool x = +-d, whichever turns the wrist less
            R = tool_down(_nearest_yaw(float(np.arctan2(d[1], d[0])), tool.preferred_yaw))
            behind = xy - d * (half + tool.pusher_half + _behind(xy, d, half, R, tool, geometry, others,
                                                                 clearance, margin))
            xy = xy + d * abs(length)
            end = xy - d * (half + tool.pusher_half)
            back = end - d * clearance
            out += [
                _wp([*behind, z_push + lift], R, label=f"above {k}"),
                _wp([*behind, z_push], R, label=f"behind {k}"),
                _wp([*end, z_push], R, careful=True, tol=PUSH_TOL, label=f"push {k}"),
                _wp([*back, z_push], R, careful=True, label=f"back {k}"),
                _wp([*back, z_push + lift], R, label=f"lift {k}"),
            ]
        return out

    if order is not None:
        return legs(order)
    orders = sorted(((0, 1), (1, 0)), key=lambda o: _farthest_behind(p_C[:2], axes, lengths, o, geometry, tool,
                                                                     clearance))
    plans = [legs(o) for o in orders]
    if not geometry.obstacles:
        return plans[0]
    rooms = [hand_room(plan, geometry, tool) for plan in plans]
    return plans[1] if rooms[0] < HAND_MARGIN and rooms[1] > rooms[0] else plans[0]


#: How far above the tallest obstacle the tool's travel passes (m): the finger tips reach 3.5 mm
#: below the endpoint (decisions: "Among obstacles the push script orders its legs ...").
OVER_MARGIN = 0.03


def over_obstacles(geometry: SceneGeometry, z: float) -> float:
    """How far above height ``z`` the tool travels to pass :data:`OVER_MARGIN` over every obstacle
    of ``geometry`` (0 without obstacles)."""
    return max((geometry.table_top_z + o.height + OVER_MARGIN - z for o in geometry.obstacles), default=0.0)


#: The room [m] a push leaves between the hand's footprint and a tall obstacle (see :func:`hand_room`).
HAND_MARGIN = 0.01


def hand_room(waypoints, geometry: SceneGeometry, tool: Tool) -> float:
    """The smallest distance [m] between the hand's footprint (a disc of ``tool.hand_radius``
    round the tool axis) and the footprint of any obstacle of ``geometry`` taller than the hand's
    lower end, while the tool works low: along each pair of consecutive ``waypoints`` at the
    lowest height, the legs from coming down to backing off; ``inf`` when no obstacle is that tall."""
    low = min(w.p[2] for w in waypoints)
    hand_bottom = low - geometry.table_top_z + tool.hand_height
    tall = [np.asarray(o.footprint) for o in geometry.obstacles if o.height > hand_bottom]
    if not tall:
        return np.inf
    at = [abs(w.p[2] - low) < 1e-6 for w in waypoints]
    paths = [np.array([a.p[:2], b.p[:2]]) for (a, a_low), (b, b_low) in pairwise(zip(waypoints, at))
             if a_low and b_low]
    paths = paths or [np.array([w.p[:2], np.add(w.p[:2], 1e-9)]) for w, w_low in zip(waypoints, at) if w_low]
    return min(polygon_distance(path, foot) for path in paths for foot in tall) - tool.hand_radius


def _behind(xy, d, half, R, tool: Tool, geometry: SceneGeometry, others, clearance: float, margin: float) -> float:
    """How far behind the cube's face (beyond the pusher) the tool comes down for a leg along ``d``:
    ``clearance``, or the first of 5 mm steps beyond it whose tool footprint keeps ``margin`` from
    every cube of ``others`` (the farthest-reaching step when none does)."""
    if not len(others):
        return clearance
    tool_size = (2 * tool.pusher_half, 2 * tool.finger_span, 0.0)
    cubes = [footprint_xy(o_xy, yaw_rotation(np.degrees(o_yaw)), geometry.cube_size) for o_xy, o_yaw in others]
    best, best_gap = clearance, -np.inf
    for c in np.arange(clearance, MAX_BEHIND + 1e-9, 0.005):
        foot = footprint_xy(xy - d * (half + tool.pusher_half + c), R, tool_size)
        gap = min(polygon_distance(foot, cube) for cube in cubes)
        if gap >= margin:
            return float(c)
        if gap > best_gap:
            best, best_gap = float(c), gap
    return best


def polygon_distance(a, b) -> float:
    """The distance between two convex polygons (vertex arrays (N, 2), any order); 0 when they overlap."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if not polygons_separated(a, b):
        return 0.0
    # disjoint convex sets: the closest pair has a vertex on one side; a segment between two
    # vertices that is not an edge lies inside its polygon, so all vertex pairs may be taken
    return min(_point_segment(p, q, r) for src, dst in ((a, b), (b, a)) for p in src
               for i, q in enumerate(dst) for r in dst[i + 1:])


def _point_segment(p, q, r) -> float:
    """The distance from point ``p`` to the segment ``q r``."""
    e = r - q
    s = np.clip((p - q) @ e / (e @ e), 0.0, 1.0)
    return float(np.linalg.norm(p - (q + s * e)))


def _farthest_behind(xy, axes, lengths, order, geometry, tool, clearance) -> float:
    """The largest distance from the shoulder of the points the tool comes down at, for a leg order.

    The legs are done in the order that keeps the arm nearest to its shoulder (the far corners
    of the table are where Baxter's arm runs out of reach gripper-down).
    """
    xy = np.array(xy, dtype=float)
    worst = 0.0
    for k in order:
        if abs(lengths[k]) < 1e-9:
            continue
        d = np.sign(lengths[k]) * axes[k]
        behind = xy - d * (0.5 * geometry.cube_size[k] + tool.pusher_half + clearance)
        worst = max(worst, float(np.linalg.norm(behind - np.asarray(tool.shoulder_xy))))
        xy = xy + d * abs(lengths[k])
    return worst


def _nearest_yaw(yaw: float, preferred: float) -> float:
    """``yaw`` or ``yaw + pi`` (same pushing face for a symmetric tool), nearest to ``preferred``."""
    best = min((yaw, yaw + np.pi), key=lambda a: abs(wrap_angle(a - preferred)))
    return float(wrap_angle(best))


def target_slots(geometry: SceneGeometry, n: int) -> list[np.ndarray]:
    """Where each of ``n`` cubes should end in the target area: side by side along world y
    (along x if the area is longer in x), so that the last push legs, along x, pass each other."""
    c = np.asarray(geometry.target.center_xy, dtype=float)
    if n == 1:
        return [c]
    hx, hy = geometry.target.half_xy
    along_y = hy >= hx
    axis = np.array([0.0, 1.0]) if along_y else np.array([1.0, 0.0])
    span = (hy if along_y else hx) - 0.5 * geometry.cube_size[1 if along_y else 0]
    return [c + axis * s for s in np.linspace(-0.5 * span, 0.5 * span, n)]


def cube_slots(name: str, geometry: SceneGeometry, cubes: list[int] | None = None) -> dict[int, np.ndarray]:
    """The slot (target xy) of each cube task ``name`` moves, by cube index, in the order they are moved.

    The ``k``-th of ``cubes`` (default :func:`task_cubes`: nearest to the target first) goes to
    the ``k``-th of :func:`target_slots`; the demonstrator pushes it there and the judge measures
    its error from there.  The reach task moves no cube: empty.
    """
    if name == "reach":
        return {}
    cubes = task_cubes(name, geometry) if cubes is None else list(cubes)
    return dict(zip(cubes, target_slots(geometry, len(cubes))))


def task_cubes(name: str, geometry: SceneGeometry) -> list[int]:
    """Indices of the cubes task ``name`` moves: the ones nearest to the target, nearest first."""
    s = spec(name)
    if len(geometry.cubes_xy) < s.n_cubes:
        raise field_error(ParameterError, "cubes", len(geometry.cubes_xy),
                          f"task {name} needs {s.n_cubes} cube(s)")
    c = np.asarray(geometry.target.center_xy)
    order = sorted(range(len(geometry.cubes_xy)), key=lambda i: np.linalg.norm(geometry.cube_p(i)[:2] - c))
    return order[: s.n_cubes]


def task_waypoints(name: str, geometry: SceneGeometry, tool: Tool, cubes: list[int] | None = None,
                   min_leg: float = 0.005) -> list[Waypoint]:
    """The operator's script for task ``name`` on ``geometry`` (moving ``cubes``, default :func:`task_cubes`).

    A push leg shorter than ``min_leg`` is left out (the operator would not make it); with
    ``min_leg=0`` every cube gets both legs, however short (see :func:`.sequence.plan_sequence`).
    With ``tool.start`` the script begins with a ``rise`` straight up from it (see :class:`Tool`;
    decisions: "A script rises straight up from its start first").
    """
    out = _task_waypoints(name, geometry, tool, cubes, min_leg)
    if tool.start is None:
        return out
    x, y, z = tool.start
    return [_wp((x, y, max(z, out[0].p[2])), tool_down(tool.preferred_yaw), label="rise"), *out]


def _task_waypoints(name, geometry, tool, cubes, min_leg) -> list[Waypoint]:
    cubes = task_cubes(name, geometry) if cubes is None else list(cubes)
    if name == "reach":
        return reach_waypoints(geometry, tool, cubes[0])
    slots = cube_slots(name, geometry, cubes)
    if name in ("push-one", "push-two"):
        out: list[Waypoint] = []
        at = {i: (geometry.cube_p(i)[:2], geometry.cubes_yaw[i]) for i in range(len(geometry.cubes_xy))}
        for i, slot in slots.items():
            others = [pose for j, pose in at.items() if j != i]
            out += push_waypoints(geometry, tool, i, slot, min_leg=min_leg, others=others)
            at[i] = (np.asarray(slot, dtype=float), geometry.cubes_yaw[i])  # pushed there along its axes
        return out
    return pick_place_waypoints(geometry, tool, cubes[0], slots[cubes[0]])


def pick_place_waypoints(geometry: SceneGeometry, tool: Tool, cube: int, goal_xy,
                         lift: float = 0.10) -> list[Waypoint]:
    """Open, come down over the cube, close, lift (by ``lift``, or over every obstacle:
    :func:`over_obstacles`), carry over the goal, lower, open, lift."""
    p_C = geometry.cube_p(cube)
    # the jaw closes (tool y) across the cube's narrow side, heading chosen to turn the wrist least
    R = tool_down(_nearest_yaw(geometry.cubes_yaw[cube], tool.preferred_yaw))
    grasp = p_C + np.array([0, 0, tool.grasp_depth])
    place = np.array([goal_xy[0], goal_xy[1], grasp[2] + 0.002])
    up = np.array([0, 0, max(lift, over_obstacles(geometry, grasp[2]))])
    return [
        _wp(grasp + up, R, gripper=tool.open_width, label="above"),
        _wp(grasp, R, careful=True, gripper=tool.closed_width, label="grasp"),
        _wp(grasp + up, R, careful=True, label="lift"),
        _wp(place + up, R, careful=True, label="carry"),
        _wp(place, R, careful=True, gripper=tool.open_width, label="place"),
        _wp(place + up, R, label="retreat"),
    ]
