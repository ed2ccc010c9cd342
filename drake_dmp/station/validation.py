"""The one check of a scenario: every bad value is a ScenarioError naming its field path and value.

:func:`check_keys` runs on the raw YAML before the typed load (unknown and renamed keys, wrongly
typed numbers, with their full path); :func:`validate_scenario` on the loaded dataclass: signs and
bounds, arm angles inside the model's joint limits, the jaw range, cubes and target area on the
table, cubes not overlapping, obstacles on the table clear of the cubes and the target area, and
each cube within the measured gripper-down reach
(:mod:`~drake_dmp.station.workspace`) of an active arm.  It reads the scenario by its fields only,
so it needs none of the scenario module's classes.
"""

from __future__ import annotations

import dataclasses as dc
import math
import types
import typing

import numpy as np

from ..errors import ScenarioError, field_error
from . import facts, workspace
from .geometry import footprint_xy, polygons_separated, yaw_rotation

TABLE_HEIGHT_RANGE = (0.60, 0.90)
BASE_HEIGHT_RANGE = (0.80, 1.10)
#: Baxter's rated payload per arm [kg].
MAX_CUBE_MASS = 2.2
MAX_FRICTION = 2.0
#: Largest cube side [m] (the station is about table-top objects).
MAX_CUBE_SIZE = 0.3
#: Obstacle shapes and the number of their ``size`` values.
OBSTACLE_SIZES = {"box": 3, "cylinder": 2}
#: Largest obstacle extent [m] (table-top clutter).
MAX_OBSTACLE_SIZE = 0.5
#: Largest plant step [s]: diff IK, the PD actuators and SAP contact are tuned for 5-10 ms.
MAX_TIME_STEP = 0.02
#: Drake's contact models the scene supports (Baxter's links have no hydroelastic properties).
CONTACT_MODELS = ("hydroelastic_with_fallback", "point")
#: The SAP family of discrete approximations (TAMSI is deprecated).
APPROXIMATIONS = ("sap", "lagged", "similar")
#: Keys of older scenario files and where they live now.
RENAMED_KEYS = {
    **{f"plant.{k}": f"contact.{k}" for k in ("hydroelastic_modulus", "rigid_table", "hunt_crossley_dissipation",
                                               "point_stiffness", "corner_sphere_radius")},
    "visualization.enabled": "visualization.enable_meshcat_creation",
}
_CONTROL_POSITIVE = ("diff_ik_period", "max_endpoint_speed", "max_endpoint_angular_speed", "arm_kp", "arm_kd",
                     "gripper_kp", "gripper_kd", "gripper_force_limit", "unreachable_position_tol",
                     "unreachable_angle_tol_deg", "unreachable_after", "blocked_position_tol", "blocked_angle_tol_deg")


# --------------------------------------------------------------------------------------------
# the raw YAML, before the typed load

def check_keys(raw, schema, path: str = "") -> None:
    """Name unknown or renamed keys and wrongly typed leaves of ``raw`` by their full path."""
    fields = _fields(schema)
    if fields is None or not isinstance(raw, dict):
        return
    for key, value in raw.items():
        where = f"{path}.{key}" if path else str(key)
        if where in RENAMED_KEYS:
            raise field_error(ScenarioError, where, value, f"renamed: now {RENAMED_KEYS[where]}")
        if key not in fields:
            raise field_error(ScenarioError, where, value, f"unknown key; allowed: {sorted(fields)}")
        _check_value(value, fields[key], where)


def _check_value(value, annotation, where: str) -> None:
    sub = _schema_of(annotation)
    if sub is None:
        _check_leaf(value, annotation, where)
    elif typing.get_origin(annotation) is list:
        if not isinstance(value, list):
            raise field_error(ScenarioError, where, value, f"must be a list of mappings ({sub.__name__})")
        for i, item in enumerate(value):
            if not isinstance(item, dict):
                raise field_error(ScenarioError, f"{where}[{i}]", item, f"must be a mapping ({sub.__name__})")
            check_keys(item, sub, f"{where}[{i}]")
    elif value is None and _optional(annotation):
        return
    elif not isinstance(value, dict):
        what = "null" if value is None else type(value).__name__
        raise field_error(ScenarioError, where, value, f"must be a mapping ({sub.__name__}), not {what}")
    else:
        check_keys(value, sub, where)


def _fields(schema) -> dict | None:
    """Field name -> annotation of a dataclass or of a pydrake config struct (``__fields__``)."""
    if dc.is_dataclass(schema):
        return typing.get_type_hints(schema)
    if isinstance(schema, type) and hasattr(schema, "__fields__"):
        return {f.name: f.type for f in schema.__fields__}
    return None


def _schema_of(annotation):
    """The config class inside an annotation such as ``list[CubeConfig]`` or ``X | None``."""
    if _fields(annotation) is not None:
        return annotation
    for arg in typing.get_args(annotation):
        found = _schema_of(arg)
        if found is not None:
            return found
    return None


def _optional(annotation) -> bool:
    return typing.get_origin(annotation) in (typing.Union, types.UnionType) and type(None) in typing.get_args(annotation)


def _is_number(value) -> bool:
    """A YAML scalar the typed load reads as a float (untyped YAML 1.1 reads ``5.0e6`` as a string)."""
    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float)):
        return True
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return False
        return True
    return False


def _check_leaf(value, annotation, where: str) -> None:
    kind = annotation
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        if value is None:
            return
        kind = next(a for a in typing.get_args(annotation) if a is not type(None))
    if typing.get_origin(kind) is list and typing.get_args(kind) == (float,):
        if not (isinstance(value, list) and all(_is_number(v) for v in value)):
            raise field_error(ScenarioError, where, value, "must be a list of numbers")
    elif kind is float and not _is_number(value):
        raise field_error(ScenarioError, where, value, "must be a number")
    elif kind is str and not isinstance(value, str):
        raise field_error(ScenarioError, where, value, "must be a string")


# --------------------------------------------------------------------------------------------
# the loaded scenario

def validate_scenario(s, *, check_target: bool = True):
    """Check a scenario's values; raise :class:`ScenarioError` naming the first bad field.

    Parameters
    ----------
    s
        A :class:`~drake_dmp.station.scenario.Scenario`.
    check_target
        Also require the target area on the table and within reach (the station only draws it;
        the tasks may judge against a target placed elsewhere on purpose).

    Returns
    -------
    Scenario
        ``s`` itself.
    """
    _check_types(s)
    _check_plant(s.plant, s.contact)
    _check_table_and_baxter(s.table, s.baxter)
    for i, cube in enumerate(s.cubes):
        _check_cube(s, i, cube)
    if s.target_area is not None and check_target:
        _check_target(s)
    for i, obstacle in enumerate(s.obstacles):
        _check_obstacle(s, i, obstacle)
    _check_control(s.control, s.plant.time_step)
    _finite("simulator.target_realtime_rate", s.simulator.target_realtime_rate)
    if s.simulator.target_realtime_rate < 0:
        raise field_error(ScenarioError, "simulator.target_realtime_rate", s.simulator.target_realtime_rate, "must be >= 0")
    _positive("visualization.publish_period", s.visualization.publish_period)
    _positive("logging.rate_hz", s.logging.rate_hz)
    return s


def _check_types(s) -> None:
    """Each section of a Python-built scenario is of its declared class."""
    if not dc.is_dataclass(s):
        raise field_error(ScenarioError, "scenario", type(s).__name__, "must be a Scenario")
    for name, annotation in typing.get_type_hints(type(s)).items():
        value, sub = getattr(s, name), _schema_of(annotation)
        if typing.get_origin(annotation) is list:
            if not isinstance(value, list) or not all(isinstance(c, sub) for c in value):
                raise field_error(ScenarioError, name, value, f"must be a list of {sub.__name__}")
        elif value is None and _optional(annotation):
            continue
        elif sub is not None and not isinstance(value, sub):
            raise field_error(ScenarioError, name, value, f"must be a {sub.__name__}")


def _check_plant(p, contact) -> None:
    _positive("plant.time_step", p.time_step)
    if p.time_step > MAX_TIME_STEP:
        raise field_error(ScenarioError, "plant.time_step", p.time_step, f"must be <= {MAX_TIME_STEP} s")
    if p.discrete_contact_approximation not in APPROXIMATIONS:
        raise field_error(ScenarioError, "plant.discrete_contact_approximation", p.discrete_contact_approximation,
                          f"must be one of {APPROXIMATIONS} (SAP family; TAMSI is deprecated)")
    if p.contact_model == "hydroelastic":
        raise field_error(ScenarioError, "plant.contact_model", p.contact_model,
                          "renamed: now 'hydroelastic_with_fallback' (Drake's name; Baxter's links use point contact)")
    if p.contact_model not in CONTACT_MODELS:
        raise field_error(ScenarioError, "plant.contact_model", p.contact_model, f"must be one of {CONTACT_MODELS}")
    for name in ("hydroelastic_modulus", "point_stiffness", "corner_sphere_radius"):
        _positive(f"contact.{name}", getattr(contact, name))
    _finite("contact.hunt_crossley_dissipation", contact.hunt_crossley_dissipation)
    if contact.hunt_crossley_dissipation < 0:
        raise field_error(ScenarioError, "contact.hunt_crossley_dissipation", contact.hunt_crossley_dissipation,
                          "must be >= 0")


def _check_table_and_baxter(t, b) -> None:
    _in_range("baxter.base_height", b.base_height, *BASE_HEIGHT_RANGE, " m")
    _vector("table.size", t.size, 2, positive=True)
    _vector("table.xy", t.xy, 2)
    _positive("table.thickness", t.thickness)
    _in_range("table.friction", t.friction, 1e-6, MAX_FRICTION)
    _in_range("table.height", t.height, *TABLE_HEIGHT_RANGE, " m (the reach study's range)")
    if not 0 < t.height - t.thickness:
        raise field_error(ScenarioError, "table.height", t.height, "must exceed table.thickness (the floor is z=0)")
    if t.xy[0] - 0.5 * t.size[0] < 0.25:
        raise field_error(ScenarioError, "table.xy", t.xy, "the table's near edge must stay >= 0.25 m in front "
                          "of Baxter's base (it would cut the pedestal)")
    if b.initial_pose not in facts.NAMED_POSES:
        raise field_error(ScenarioError, "baxter.initial_pose", b.initial_pose, f"must be one of {tuple(facts.NAMED_POSES)}")
    for side in facts.SIDES:
        if getattr(b, f"{side}_q") is not None:
            _arm_angles(f"baxter.{side}_q", side, getattr(b, f"{side}_q"))
    arms = b.active_arms
    if (not isinstance(arms, (list, tuple)) or not arms or any(a not in facts.SIDES for a in arms)
            or len(set(arms)) != len(arms)):
        raise field_error(ScenarioError, "baxter.active_arms", arms, "must be a non-empty subset of left/right")
    if b.initial_gripper_width is not None:
        lo = max(facts.jaw_gap_range(side)[0] for side in facts.SIDES)
        hi = min(facts.jaw_gap_range(side)[1] for side in facts.SIDES)
        _in_range("baxter.initial_gripper_width", b.initial_gripper_width, round(lo, 4), round(hi, 4),
                  " m (the jaw range of both hands; per-hand widths: Station.set_initial_conditions)")


def _check_name(where: str, name, earlier, what: str) -> None:
    """``name`` is an identifier not among the ``earlier`` items' names."""
    if not isinstance(name, str) or not name or not name.replace("_", "").isalnum():
        raise field_error(ScenarioError, f"{where}.name", name, "must be a non-empty identifier")
    if name in {other.name for other in earlier}:
        raise field_error(ScenarioError, f"{where}.name", name, f"duplicate {what} name")


def _check_cube(s, i: int, c) -> None:
    where = f"cubes[{i}]"
    _check_name(where, c.name, s.cubes[:i], "cube")
    _vector(f"{where}.size", c.size, 3, positive=True)
    if max(c.size) > MAX_CUBE_SIZE:
        raise field_error(ScenarioError, f"{where}.size", c.size, f"sides must be <= {MAX_CUBE_SIZE} m")
    _positive(f"{where}.mass", c.mass)
    if c.mass > MAX_CUBE_MASS:
        raise field_error(ScenarioError, f"{where}.mass", c.mass, f"must be <= {MAX_CUBE_MASS} kg (Baxter's payload)")
    _in_range(f"{where}.friction", c.friction, 1e-6, MAX_FRICTION)
    _vector(f"{where}.xy", c.xy, 2)
    _in_range(f"{where}.yaw_deg", c.yaw_deg, -360.0, 360.0, " deg")
    _vector(f"{where}.color", c.color, 4)
    for k, v in enumerate(c.color):
        _in_range(f"{where}.color[{k}]", v, 0.0, 1.0, " (RGBA)")
    if not _on_table(cube_footprint(c), s.table):
        raise field_error(ScenarioError, f"{where}.xy", c.xy, "the cube's footprint is not on the table")
    for j, other in enumerate(s.cubes[:i]):
        if not polygons_separated(cube_footprint(c), cube_footprint(other)):
            raise field_error(ScenarioError, f"{where}.xy", c.xy, f"overlaps cubes[{j}] ({other.name!r})")
    _check_reach(f"{where}.xy", c.xy, s.table.height + 0.5 * c.size[2], s.baxter)


def _check_obstacle(s, i: int, o) -> None:
    where = f"obstacles[{i}]"
    _check_name(where, o.name, s.obstacles[:i], "obstacle")
    if o.shape not in OBSTACLE_SIZES:
        raise field_error(ScenarioError, f"{where}.shape", o.shape, f"must be one of {tuple(OBSTACLE_SIZES)}")
    what = "(sx, sy, sz)" if o.shape == "box" else "(radius, height)"
    if not isinstance(o.size, (list, tuple)) or len(o.size) != OBSTACLE_SIZES[o.shape]:
        raise field_error(ScenarioError, f"{where}.size", o.size, f"a {o.shape} takes {what}")
    _vector(f"{where}.size", o.size, OBSTACLE_SIZES[o.shape], positive=True)
    if max(o.size) > MAX_OBSTACLE_SIZE:
        raise field_error(ScenarioError, f"{where}.size", o.size, f"extents must be <= {MAX_OBSTACLE_SIZE} m")
    _vector(f"{where}.xy", o.xy, 2)
    _in_range(f"{where}.yaw_deg", o.yaw_deg, -360.0, 360.0, " deg")
    foot = obstacle_footprint(o)
    if not _on_table(foot, s.table):
        raise field_error(ScenarioError, f"{where}.xy", o.xy, "the obstacle's footprint is not on the table")
    for j, cube in enumerate(s.cubes):
        if not polygons_separated(foot, cube_footprint(cube)):
            raise field_error(ScenarioError, f"{where}.xy", o.xy, f"overlaps cubes[{j}] ({cube.name!r})")
    a = s.target_area
    if a is not None and not polygons_separated(foot, footprint_xy(a.xy, yaw_rotation(0.0), [*a.size, 0.0])):
        raise field_error(ScenarioError, f"{where}.xy", o.xy, "overlaps the target area")


def obstacle_footprint(obstacle, sides: int = 16) -> np.ndarray:
    """Corners of a scenario obstacle's footprint on the table in world xy: (4, 2) for a box, a
    circumscribed ``sides``-gon for a cylinder."""
    if obstacle.shape == "box":
        return footprint_xy(obstacle.xy, yaw_rotation(obstacle.yaw_deg), obstacle.size)
    r = obstacle.size[0] / math.cos(math.pi / sides)
    a = np.linspace(0.0, 2 * math.pi, sides, endpoint=False)
    return np.asarray(obstacle.xy, dtype=float) + r * np.column_stack([np.cos(a), np.sin(a)])


def _check_target(s) -> None:
    a, t = s.target_area, s.table
    _vector("target_area.size", a.size, 2, positive=True)
    _vector("target_area.xy", a.xy, 2)
    hx, hy = 0.5 * a.size[0], 0.5 * a.size[1]
    corners = [(a.xy[0] + sx * hx, a.xy[1] + sy * hy) for sx in (-1, 1) for sy in (-1, 1)]
    if not _on_table(corners, t):
        raise field_error(ScenarioError, "target_area.xy", a.xy, "the target area is not on the table")
    half = 0.5 * (s.cubes[0].size[2] if s.cubes else 0.045)
    _check_reach("target_area.xy", a.xy, t.height + half, s.baxter)


def _check_control(k, time_step: float) -> None:
    for name in _CONTROL_POSITIVE:
        _positive(f"control.{name}", getattr(k, name))
    _in_range("control.velocity_limit_scale", k.velocity_limit_scale, 1e-6, 1.0)
    _in_range("control.unreachable_progress", k.unreachable_progress, 0.0, 1.0)
    _finite("control.joint_centering_gain", k.joint_centering_gain)
    if k.joint_centering_gain < 0:
        raise field_error(ScenarioError, "control.joint_centering_gain", k.joint_centering_gain, "must be >= 0")
    for side in facts.SIDES:
        if getattr(k, f"{side}_posture") is not None:
            _arm_angles(f"control.{side}_posture", side, getattr(k, f"{side}_posture"))
    if k.diff_ik_period < time_step:
        raise field_error(ScenarioError, "control.diff_ik_period", k.diff_ik_period,
                          f"must be >= plant.time_step={time_step}")


def cube_footprint(cube) -> np.ndarray:
    """Corners (4, 2) of a scenario cube's footprint on the table, in world xy."""
    return footprint_xy(cube.xy, yaw_rotation(cube.yaw_deg), cube.size)


def _on_table(points, table) -> bool:
    hx, hy = 0.5 * table.size[0], 0.5 * table.size[1]
    return all(abs(x - table.xy[0]) <= hx + 1e-12 and abs(y - table.xy[1]) <= hy + 1e-12 for x, y in points)


def _check_reach(field: str, xy, z: float, baxter) -> None:
    """``xy`` at height ``z`` is inside the measured gripper-down reach of an active arm."""
    arms = baxter.active_arms
    margins = {a: workspace.reach_margin(a, xy, z, baxter.base_height) for a in arms}
    best = max(margins, key=margins.get)
    if margins[best] < 0:
        raise field_error(ScenarioError, field, list(xy),
                          f"outside the measured reach of the active arm(s) {list(arms)}: gripper down at "
                          f"z={z:.3f} m the {best} arm falls {100 * -margins[best]:.1f} cm short "
                          "(drake_dmp.station.reach)")


def _is_real(v) -> bool:
    return isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)


def _positive(field: str, value) -> None:
    if not (_is_real(value) and math.isfinite(value) and value > 0):
        raise field_error(ScenarioError, field, value, "must be a positive finite number")


def _finite(field: str, value) -> None:
    if not (_is_real(value) and math.isfinite(value)):
        raise field_error(ScenarioError, field, value, "must be a finite number")


def _in_range(field: str, value, lo: float, hi: float, unit: str = "") -> None:
    _finite(field, value)
    if not lo <= value <= hi:
        raise field_error(ScenarioError, field, value, f"must be in [{lo}, {hi}]{unit}")


def _vector(field: str, value, n: int, positive: bool = False) -> None:
    if not isinstance(value, (list, tuple, np.ndarray)) or len(value) != n:
        raise field_error(ScenarioError, field, value, f"must be a list of {n} finite numbers")
    for i, v in enumerate(value):
        if not (_is_real(v) and math.isfinite(v)):
            raise field_error(ScenarioError, f"{field}[{i}]", v, "must be a finite number")
    if positive and not all(v > 0 for v in value):
        raise field_error(ScenarioError, field, value, "sizes must be positive")


def _arm_angles(field: str, side: str, q) -> None:
    """7 finite angles inside the model's limits of arm ``side``."""
    _vector(field, q, 7)
    facts.check_arm_limits(side, q, field, ScenarioError)
