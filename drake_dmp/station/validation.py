"""Validation of a :class:`~drake_dmp.station.scenario.Scenario`: every bad value is a ScenarioError
naming its field path and value, e.g. ``cubes[1].size=[0.045, -0.028, 0.045]: sizes must be positive``.

Besides types and signs it bounds what the station can physically do:

* the table top between :data:`TABLE_HEIGHT_RANGE` and Baxter's base between
  :data:`BASE_HEIGHT_RANGE` (the reach study covers these);
* arm angles (``baxter.<side>_q``, ``control.<side>_posture``) inside the model's joint limits
  (read from the URDF, :mod:`drake_dmp.station.facts`);
* ``baxter.initial_gripper_width`` inside the jaw range of both hands (it is used for both);
* colours in [0, 1]; cube mass up to Baxter's payload, friction up to :data:`MAX_FRICTION`;
* cubes and the target area on the table, cubes not overlapping, and each within the *measured*
  reach (gripper down, :mod:`drake_dmp.station.workspace`) of at least one active arm.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ScenarioError, field_error
from . import facts, workspace
from .geometry import footprint_xy, polygons_separated, yaw_rotation

TABLE_HEIGHT_RANGE = (0.60, 0.90)
BASE_HEIGHT_RANGE = (0.80, 1.10)
#: Baxter's rated payload per arm (Rethink's hardware specification: 2.2 kg incl. the gripper).
MAX_CUBE_MASS = 2.2
MAX_FRICTION = 2.0
#: Largest cube side [m] (the station is about table-top objects).
MAX_CUBE_SIZE = 0.3
#: Largest plant step: diff IK, the PD actuators and SAP contact are tuned for 5-10 ms.
MAX_TIME_STEP = 0.02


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


def cube_footprint(cube) -> np.ndarray:
    """Corners (4, 2) of a scenario cube's footprint on the table, in world xy."""
    return footprint_xy(cube.xy, yaw_rotation(cube.yaw_deg), cube.size)


def _on_table(points, table) -> bool:
    hx, hy = 0.5 * table.size[0], 0.5 * table.size[1]
    return all(abs(x - table.xy[0]) <= hx + 1e-12 and abs(y - table.xy[1]) <= hy + 1e-12 for x, y in points)


def _check_reach(field: str, xy, z: float, s) -> None:
    """``xy`` at height ``z`` is inside the measured gripper-down reach of an active arm."""
    arms = s.baxter.active_arms
    margins = {a: workspace.reach_margin(a, xy, z, s.baxter.base_height) for a in arms}
    best = max(margins, key=margins.get)
    if margins[best] < 0:
        raise field_error(ScenarioError, field, list(xy),
                          f"outside the measured reach of the active arm(s) {list(arms)}: gripper down at "
                          f"z={z:.3f} m the {best} arm falls {100 * -margins[best]:.1f} cm short "
                          "(drake_dmp.station.reach)")


def validate_scenario(s):
    """Check a scenario's values; raise :class:`ScenarioError` naming the first bad field."""
    p = s.plant
    _positive("plant.time_step", p.time_step)
    if p.time_step > MAX_TIME_STEP:
        raise field_error(ScenarioError, "plant.time_step", p.time_step, f"must be <= {MAX_TIME_STEP} s")
    from .scenario import APPROXIMATIONS, CONTACT_MODELS, NAMED_POSES, SIDES

    if p.discrete_contact_approximation not in APPROXIMATIONS:
        raise field_error(ScenarioError, "plant.discrete_contact_approximation", p.discrete_contact_approximation,
                          f"must be one of {APPROXIMATIONS} (SAP family; TAMSI is deprecated)")
    if p.contact_model not in CONTACT_MODELS:
        raise field_error(ScenarioError, "plant.contact_model", p.contact_model, f"must be one of {CONTACT_MODELS}")
    for name in ("hydroelastic_modulus", "point_stiffness", "corner_sphere_radius"):
        _positive(f"plant.{name}", getattr(p, name))
    _finite("plant.hunt_crossley_dissipation", p.hunt_crossley_dissipation)
    if p.hunt_crossley_dissipation < 0:
        raise field_error(ScenarioError, "plant.hunt_crossley_dissipation", p.hunt_crossley_dissipation, "must be >= 0")

    b = s.baxter
    _in_range("baxter.base_height", b.base_height, *BASE_HEIGHT_RANGE, " m")
    t = s.table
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

    if b.initial_pose not in NAMED_POSES:
        raise field_error(ScenarioError, "baxter.initial_pose", b.initial_pose, f"must be one of {NAMED_POSES}")
    for side in SIDES:
        if getattr(b, f"{side}_q") is not None:
            _arm_angles(f"baxter.{side}_q", side, getattr(b, f"{side}_q"))
    if (not isinstance(b.active_arms, (list, tuple)) or not b.active_arms or any(a not in SIDES for a in b.active_arms)
            or len(set(b.active_arms)) != len(b.active_arms)):
        raise field_error(ScenarioError, "baxter.active_arms", b.active_arms, "must be a non-empty subset of left/right")
    if b.initial_gripper_width is not None:
        lo = max(facts.jaw_gap_range(side)[0] for side in SIDES)
        hi = min(facts.jaw_gap_range(side)[1] for side in SIDES)
        _in_range("baxter.initial_gripper_width", b.initial_gripper_width, round(lo, 4), round(hi, 4),
                  " m (the jaw range of both hands; per-hand widths: Station.set_initial_conditions)")

    names = set()
    for i, c in enumerate(s.cubes):
        where = f"cubes[{i}]"
        if not isinstance(c.name, str) or not c.name or not c.name.replace("_", "").isalnum():
            raise field_error(ScenarioError, f"{where}.name", c.name, "must be a non-empty identifier")
        if c.name in names:
            raise field_error(ScenarioError, f"{where}.name", c.name, "duplicate cube name")
        names.add(c.name)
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
        if not _on_table(cube_footprint(c), t):
            raise field_error(ScenarioError, f"{where}.xy", c.xy, "the cube's footprint is not on the table")
        for j, other in enumerate(s.cubes[:i]):
            if not polygons_separated(cube_footprint(c), cube_footprint(other)):
                raise field_error(ScenarioError, f"{where}.xy", c.xy, f"overlaps cubes[{j}] ({other.name!r})")
        _check_reach(f"{where}.xy", c.xy, s.cube_center_z(c), s)

    if s.target_area is not None:
        a = s.target_area
        _vector("target_area.size", a.size, 2, positive=True)
        _vector("target_area.xy", a.xy, 2)
        hx, hy = 0.5 * a.size[0], 0.5 * a.size[1]
        corners = [(a.xy[0] + sx * hx, a.xy[1] + sy * hy) for sx in (-1, 1) for sy in (-1, 1)]
        if not _on_table(corners, t):
            raise field_error(ScenarioError, "target_area.xy", a.xy, "the target area is not on the table")
        half = 0.5 * (s.cubes[0].size[2] if s.cubes else 0.045)
        _check_reach("target_area.xy", a.xy, t.height + half, s)

    k = s.control
    for name in ("diff_ik_period", "max_endpoint_speed", "max_endpoint_angular_speed", "arm_kp", "arm_kd",
                 "gripper_kp", "gripper_kd", "gripper_force_limit", "unreachable_position_tol",
                 "unreachable_angle_tol_deg", "unreachable_after", "blocked_position_tol", "blocked_angle_tol_deg"):
        _positive(f"control.{name}", getattr(k, name))
    _in_range("control.velocity_limit_scale", k.velocity_limit_scale, 1e-6, 1.0)
    _in_range("control.unreachable_progress", k.unreachable_progress, 0.0, 1.0)
    _finite("control.joint_centering_gain", k.joint_centering_gain)
    if k.joint_centering_gain < 0:
        raise field_error(ScenarioError, "control.joint_centering_gain", k.joint_centering_gain, "must be >= 0")
    for side in SIDES:
        if getattr(k, f"{side}_posture") is not None:
            _arm_angles(f"control.{side}_posture", side, getattr(k, f"{side}_posture"))
    if k.diff_ik_period < p.time_step:
        raise field_error(ScenarioError, "control.diff_ik_period", k.diff_ik_period,
                          f"must be >= plant.time_step={p.time_step}")

    _finite("simulator.target_realtime_rate", s.simulator.target_realtime_rate)
    if s.simulator.target_realtime_rate < 0:
        raise field_error(ScenarioError, "simulator.target_realtime_rate", s.simulator.target_realtime_rate, "must be >= 0")
    _positive("visualization.publish_period", s.visualization.publish_period)
    _positive("logging.rate_hz", s.logging.rate_hz)
    return s
