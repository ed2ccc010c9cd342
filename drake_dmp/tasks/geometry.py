"""The task-relevant geometry of a scene, as plain numbers (no pydrake).

The success checks and the scripted demonstrators only need a few facts about the scene: the
table top (height and extent), the cubes (size, initial poses) and the target area.  They are
collected here in one small dataclass, filled from a station scenario by
:func:`drake_dmp.tasks.scene.scene_geometry`, so that everything downstream is a pure function
of arrays and can be tested without a simulator.

Frames follow the monogram notation of DESIGN.md: ``p_WC`` the position of a cube C in the world
W, ``R_WC`` its orientation, ``X_WE`` the endpoint (gripper tool frame) pose.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ScenarioError, field_error


@dataclass(frozen=True)
class Rect:
    """An axis-aligned rectangle on the table, ``center_xy`` +- ``half_xy`` (world frame, m)."""

    center_xy: tuple[float, float]
    half_xy: tuple[float, float]

    def __post_init__(self):
        if len(self.center_xy) != 2 or len(self.half_xy) != 2:
            raise field_error(ScenarioError, "rect", (self.center_xy, self.half_xy), "needs 2 values each")
        if not all(np.isfinite(self.center_xy)) or not all(h > 0 for h in self.half_xy):
            raise field_error(ScenarioError, "rect.half_xy", self.half_xy, "must be positive and finite")

    def contains(self, xy, margin: float = 0.0) -> np.ndarray:
        """Whether the points ``xy`` (..., 2) are inside, ``margin`` metres in from the edges."""
        d = np.abs(np.asarray(xy, dtype=float) - np.asarray(self.center_xy))
        return np.all(d <= np.asarray(self.half_xy) - margin, axis=-1)

    def moved_to(self, center_xy) -> Rect:
        return replace(self, center_xy=(float(center_xy[0]), float(center_xy[1])))


@dataclass(frozen=True)
class StandingObstacle:
    """An obstacle standing on the table: the corners of its footprint (world xy, m; a cylinder's
    by a circumscribed polygon) and its height above the table top (m)."""

    footprint: tuple[tuple[float, float], ...]
    height: float


@dataclass(frozen=True)
class SceneGeometry:
    """Table top, cubes, target area and standing obstacles of one scene (world frame, metres)."""

    table_top_z: float
    table: Rect
    cube_size: tuple[float, float, float]          # (x, y, z) extents of one cube
    cubes_xy: tuple[tuple[float, float], ...]      # initial centres on the table
    cubes_yaw: tuple[float, ...] = ()              # initial yaw of each cube (rad)
    target: Rect = field(default_factory=lambda: Rect((0.7, 0.0), (0.06, 0.06)))
    cube_names: tuple[str, ...] = ()
    obstacles: tuple[StandingObstacle, ...] = ()

    def __post_init__(self):
        if not all(s > 0 for s in self.cube_size):
            raise field_error(ScenarioError, "cube_size", self.cube_size, "must be positive")
        if not self.cubes_yaw:
            object.__setattr__(self, "cubes_yaw", tuple(0.0 for _ in self.cubes_xy))
        if not self.cube_names:
            object.__setattr__(self, "cube_names", tuple(f"cube_{i}" for i in range(len(self.cubes_xy))))

    @property
    def cube_center_z(self) -> float:
        """Height of a cube's centre when it rests on the table."""
        return self.table_top_z + 0.5 * self.cube_size[2]

    def cube_p(self, i: int) -> np.ndarray:
        """Initial centre ``p_WC`` of cube ``i``."""
        x, y = self.cubes_xy[i]
        return np.array([x, y, self.cube_center_z])

    def with_cubes(self, cubes_xy) -> SceneGeometry:
        cubes_xy = tuple((float(x), float(y)) for x, y in cubes_xy)
        yaw = tuple(self.cubes_yaw[i] if i < len(self.cubes_yaw) else 0.0 for i in range(len(cubes_xy)))
        names = tuple(self.cube_names[i] if i < len(self.cube_names) else f"cube_{i}"
                      for i in range(len(cubes_xy)))
        return replace(self, cubes_xy=cubes_xy, cubes_yaw=yaw, cube_names=names)

    def with_target(self, center_xy) -> SceneGeometry:
        return replace(self, target=self.target.moved_to(center_xy))
