"""From a station scenario to the task layer's plain :class:`SceneGeometry` (and back).

This is the only place where the tasks read the station's scenario dataclasses; a perturbed
placement (cubes and target moved) is written back into a copy of the scenario here too.
"""

from __future__ import annotations

import copy
import math

from ..errors import ScenarioError, field_error
from .geometry import Rect, SceneGeometry


def scene_geometry(scenario) -> SceneGeometry:
    """The table, cubes and target area of a :class:`drake_dmp.station.scenario.Scenario`."""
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
    )


def placed(scenario, cubes_xy=None, target_xy=None, n_cubes: int | None = None):
    """A validated copy of ``scenario`` with cubes and/or the target moved (and extra cubes dropped).

    The target area may be placed off the table on purpose (the "impossible" check of the tests):
    that copy is not re-validated for the target, only for the cubes.
    """
    from ..station.scenario import validate_scenario

    s = copy.deepcopy(scenario)
    if n_cubes is not None:
        s.cubes = s.cubes[:n_cubes]
    if cubes_xy:
        if len(cubes_xy) > len(s.cubes):
            raise field_error(ScenarioError, "cube_xy", list(cubes_xy),
                              f"{len(cubes_xy)} positions for {len(s.cubes)} cube(s)")
        for c, xy in zip(s.cubes, cubes_xy):
            c.xy = [float(xy[0]), float(xy[1])]
    target = s.target_area
    if target_xy is not None:
        s.target_area = None  # validate without it, then put it back where asked
        validate_scenario(s)
        target = copy.deepcopy(scenario.target_area)
        target.xy = [float(target_xy[0]), float(target_xy[1])]
        s.target_area = target
        return s
    return validate_scenario(s)


def station_scenario(scenario):
    """``scenario`` as the station may build it: a target area off the table (only the judge needs
    it; the station's marking is visual) is dropped from the copy the station sees."""
    from ..errors import ScenarioError as _Err
    from ..station.scenario import validate_scenario

    try:
        return validate_scenario(scenario)
    except _Err:
        s = copy.deepcopy(scenario)
        s.target_area = None
        return validate_scenario(s)


def task_scene(task: str, scenario):
    """The scene a task is demonstrated and run in: ``scenario``, except for ``push-two``.

    push-two moves both cubes with one arm, pushing each from its far side; a cube on the other
    half of the table (the default scene's second cube, at y = +0.10 m while the target is at
    y < 0) would need the pushing arm at y ~ +0.15 m, where the right arm cannot go gripper-down
    (its elbow meets the torso; measured).  Such a cube is moved to 5 cm nearer the robot and
    5 cm onto the target's side of the centre line.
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
    return placed(scenario, cubes_xy=xy) if moved else scenario
