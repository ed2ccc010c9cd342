"""The tasks' view of a station scenario: its plain numbers, and a placement as a scenario override.

:func:`scene_geometry` reads the table, cubes, target area and obstacles of a scenario into the plain
:class:`~drake_dmp.tasks.geometry.SceneGeometry` the checks and demonstrators work on (one way:
nothing is converted back).  A moved scene is an override of the scenario
(:func:`~drake_dmp.station.scenario.placement_overrides`), validated once where it is made.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ScenarioError, field_error
from ..station.geometry import footprint_xy, yaw_rotation
from ..station.scenario import Scenario, apply_overrides, placement_overrides
from .geometry import Rect, SceneGeometry, StandingObstacle


def scene_geometry(scenario: Scenario) -> SceneGeometry:
    """The table, cubes and target area of ``scenario`` as plain numbers."""
    t = scenario.table
    if not scenario.cubes:
        raise field_error(ScenarioError, "cubes", [], "the tasks need at least one cube")
    sizes = {tuple(c.size) for c in scenario.cubes}
    if len(sizes) != 1:
        raise field_error(ScenarioError, "cubes[].size", sorted(sizes), "the tasks assume equal cubes")
    a = scenario.target_area
    if a is None:
        raise field_error(ScenarioError, "target_area", None, "the tasks need a target area")
    return SceneGeometry(
        table_top_z=float(t.height),
        table=Rect((float(t.xy[0]), float(t.xy[1])), (0.5 * t.size[0], 0.5 * t.size[1])),
        cube_size=tuple(float(v) for v in scenario.cubes[0].size),
        cubes_xy=tuple((float(c.xy[0]), float(c.xy[1])) for c in scenario.cubes),
        cubes_yaw=tuple(math.radians(c.yaw_deg) for c in scenario.cubes),
        target=Rect((float(a.xy[0]), float(a.xy[1])), (0.5 * a.size[0], 0.5 * a.size[1])),
        cube_names=tuple(c.name for c in scenario.cubes),
        obstacles=tuple(_standing(scenario, o) for o in scenario.obstacles),
    )


#: Sides of the polygon standing for a cylinder's footprint (circumscribed: never smaller).
CYLINDER_SIDES = 16


def _standing(scenario: Scenario, obstacle) -> StandingObstacle:
    """``obstacle`` (an ``ObstacleConfig``) as its footprint polygon and height."""
    xy = np.asarray(obstacle.xy, dtype=float)
    if obstacle.shape == "box":
        corners = footprint_xy(xy, yaw_rotation(obstacle.yaw_deg), obstacle.size)
    else:
        a = 2 * np.pi * np.arange(CYLINDER_SIDES) / CYLINDER_SIDES
        r = float(obstacle.size[0]) / np.cos(np.pi / CYLINDER_SIDES)
        corners = xy + r * np.column_stack([np.cos(a), np.sin(a)])
    return StandingObstacle(tuple((float(x), float(y)) for x, y in corners), scenario.obstacle_height(obstacle))


def task_scene(task: str, scenario: Scenario) -> Scenario:
    """The scene a task is demonstrated and run in: ``scenario``, except for ``push-two``.

    push-two pushes both cubes with one arm from their far sides; a cube on the other half of the
    table than the target would need the arm across the centre line, where it cannot go gripper
    down.  Such a cube is moved 5 cm nearer the robot and 5 cm onto the target's side.
    """
    if task != "push-two" or scenario.target_area is None:
        return scenario
    side = 1.0 if scenario.target_area.xy[1] >= 0 else -1.0
    xy = [list(c.xy) for c in scenario.cubes]
    moved = False
    for c in xy:
        if c[1] * side < 0:
            c[0], c[1] = c[0] - 0.05, 0.05 * side
            moved = True
    return apply_overrides(scenario, placement_overrides(scenario, cubes_xy=xy)) if moved else scenario
