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
    about each Euler angle (thesis 3.2.3, last paragraph);
``start30``
    the same with up to 30 deg for the Euler components that barely change in the demonstration
    (ibid.).  From the shipped scenes' ``ready`` pose every start of both sets is within reach
    (``tests/tasks/test_start_poses.py``); a start no IK reaches (another scene's initial pose)
    is reported by execute as infeasible, not as a DMP failure.
``placement``
    cubes and target where the demonstration never put them (beyond the thesis), executed by
    sequenced DMPs with goals relative to cube and target (Nemec & Ude 2012) and roto-dilation
    scaling (Ginesi et al. 2019).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, field_error
from .geometry import Rect, SceneGeometry
from .specs import spec

SETS = ("nominal", "corners", "start", "start30", "placement")
TASK_SETS = {
    "reach": ("nominal", "corners", "start", "start30"),
    "push-one": ("nominal", "start", "start30", "placement"),
    "push-two": ("nominal", "start", "start30", "placement"),
    "pick-place": ("nominal", "start", "start30", "placement"),
}
#: Sets without randomness and their number of distinct cases (seeds ``0 .. n-1``).
FIXED_CASES = {"corners": 4}
#: An Euler component whose demonstrated range is below this "barely changes" (3.2.3): above the
#: operator's tremor in roll and pitch (5-9 deg), below a push's turn in yaw (45-95 deg).
BARELY_CHANGES_DEG = 15.0


@dataclass(frozen=True)
class Perturbation:
    set: str = "nominal"
    seed: int = 0
    start_offset: tuple[float, ...] = (0.0,) * 6   # dx, dy, dz [m], droll, dpitch, dyaw [rad]
    cubes_xy: tuple[tuple[float, float], ...] = ()
    target_xy: tuple[float, float] | None = None
    notes: dict = field(default_factory=dict)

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


def _free_spot(rng, region: Rect, avoid: list[np.ndarray], clearance: float, tries: int = 200):
    for _ in range(tries):
        xy = np.array(region.center_xy) + rng.uniform(-1, 1, 2) * np.array(region.half_xy)
        if all(np.linalg.norm(xy - a) >= clearance for a in avoid):
            return xy
    raise field_error(ParameterError, "placement", region, "no free spot found")


def draw(set_name: str, task: str, seed: int, geometry: SceneGeometry,
         euler_range_deg=(0.0, 0.0, 0.0), side: float = -1.0) -> Perturbation:
    """The perturbation of ``set_name`` for ``task`` and ``seed``.

    ``euler_range_deg`` is the demonstration's range of (roll, pitch, yaw) in degrees (decides the
    5 or 30 deg bound of the ``start`` set); ``side`` is the active arm's side (+1 left, -1 right).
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
    if set_name in ("start", "start30"):
        return Perturbation(set_name, seed,
                            start_offset=_start_offset(rng, geometry, euler_range_deg, set_name == "start30"))
    # placement: the target and the cubes somewhere new on the arm's half of the workspace
    ws = workspace(geometry)
    half = Rect((ws.center_xy[0], ws.center_xy[1] + side * 0.5 * ws.half_xy[1]),
                (ws.half_xy[0], 0.5 * ws.half_xy[1]))
    t_half = np.array(geometry.target.half_xy)
    t_region = Rect(half.center_xy, tuple(np.maximum(np.array(half.half_xy) - t_half, 0.01)))
    target = _free_spot(rng, t_region, [], 0.0)
    n = spec(task).n_cubes
    cubes: list[np.ndarray] = []
    clearance = np.linalg.norm(t_half) + 0.06
    for _ in range(n):
        cubes.append(_free_spot(rng, half, [target] + cubes, clearance if not cubes else 0.08))
    return Perturbation("placement", seed, cubes_xy=tuple((float(x), float(y)) for x, y in cubes),
                        target_xy=(float(target[0]), float(target[1])))
