"""Scenario of the Baxter station: dataclasses loaded from YAML with ``pydrake.common.yaml``.

In the style of Drake's ``MultibodyPlantConfig`` / ``SimulatorConfig``: every field has a default, a
YAML file overrides what it names, and an unknown key is an error.  All failures (unknown keys,
wrong types, negative sizes or masses, cubes overlapping each other or hanging off the table, a
target area off the table) become :class:`~drake_dmp.errors.ScenarioError` naming the field path,
e.g. ``cubes[1].size=[0.045, -0.028, 0.045]: sizes must be positive``.

Frames: world W is the floor, x forward from Baxter's face, y to its left, z up; Baxter's ``base``
is welded at (0, 0, ``baxter.base_height``).  Cube poses are given *on the table*: the centre xy in
world and a yaw about z; the height follows from the table top, so a cube can never start inside
or above the table.
"""

import dataclasses as dc
import logging
import types
import typing
from pathlib import Path

from ..errors import ScenarioError, field_error
from ..paths import scenario_path

log = logging.getLogger(__name__)

#: The thesis's cube (section 3.2): "height of 4.5 cm, length of 4.5 cm and width of 2.8 cm".
#: Stored as (x length, y width, z height); the 2.8 cm width fits the gripper's 57 mm opening.
THESIS_CUBE_SIZE = (0.045, 0.028, 0.045)

CONTACT_MODELS = ("hydroelastic", "point")
APPROXIMATIONS = ("sap", "lagged", "similar")
NAMED_POSES = ("zero", "neutral", "untucked", "tucked")
SIDES = ("left", "right")


@dc.dataclass
class PlantConfig:
    """The multibody plant and its contact; converted to Drake's ``MultibodyPlantConfig``.

    ``contact_model`` chooses how cubes touch the table and the fingers:
    ``"hydroelastic"`` makes cubes, table and finger pads compliant hydroelastic boxes;
    ``"point"`` gives each cube point contact through spheres at its eight corners against the
    table (box-on-box point contact rocks between corners) and keeps the box for the fingers.
    """

    time_step: float = 0.01
    discrete_contact_approximation: str = "lagged"
    contact_model: str = "hydroelastic"
    #: Hydroelastic modulus of cubes and finger pads [Pa] (hard plastic / rubber-like pads).
    hydroelastic_modulus: float = 5.0e6
    #: Hydroelastic option: a rigid table top (compliant cubes and pads press into it) or a compliant one.
    rigid_table: bool = True
    #: Hunt-Crossley dissipation [s/m] of all station contact.
    hunt_crossley_dissipation: float = 5.0
    #: Point-contact stiffness [N/m] of the corner spheres.
    point_stiffness: float = 2.0e4
    #: Radius of the corner spheres of the point-contact cube [m].
    corner_sphere_radius: float = 0.002


@dc.dataclass
class CubeConfig:
    """A free cube resting on the table."""

    name: str = "cube"
    size: list[float] = dc.field(default_factory=lambda: list(THESIS_CUBE_SIZE))
    mass: float = 0.05
    #: Coulomb friction (static = dynamic, as SAP uses one coefficient).
    friction: float = 0.8
    #: Centre of the cube in world xy [m]; its z follows from the table top.
    xy: list[float] = dc.field(default_factory=lambda: [0.65, 0.0])
    yaw_deg: float = 0.0
    color: list[float] = dc.field(default_factory=lambda: [0.15, 0.35, 0.85, 1.0])


@dc.dataclass
class TableConfig:
    """The table: a slab whose top is at ``height`` above the floor, centred at ``xy``."""

    size: list[float] = dc.field(default_factory=lambda: [0.6, 1.2])
    thickness: float = 0.04
    height: float = 0.78
    xy: list[float] = dc.field(default_factory=lambda: [0.70, 0.0])
    friction: float = 0.6


@dc.dataclass
class TargetAreaConfig:
    """A visual-only square marked on the table (no collision)."""

    xy: list[float] = dc.field(default_factory=lambda: [0.65, -0.3])
    size: list[float] = dc.field(default_factory=lambda: [0.15, 0.15])


@dc.dataclass
class BaxterConfig:
    """Where Baxter stands and how it starts."""

    base_height: float = 0.93
    #: Named pose of the sheet (zero/neutral/untucked/tucked) used for both arms ...
    initial_pose: str = "neutral"
    #: ... unless explicit angles (s0 ... w2) are given per arm.
    left_q: list[float] | None = None
    right_q: list[float] | None = None
    #: Arms driven by differential IK; the others (and the head) are held still.
    active_arms: list[str] = dc.field(default_factory=lambda: ["left", "right"])
    #: Initial gripper opening (inner jaw gap) [m]; ``None`` = fully open.
    initial_gripper_width: float | None = None


@dc.dataclass
class ControlConfig:
    """Differential IK and joint-level control."""

    diff_ik_period: float = 0.01
    #: Scale on the sheet's joint velocity limits used by diff IK (0, 1].
    velocity_limit_scale: float = 0.5
    #: Endpoint speed limits of diff IK [m/s] and [rad/s].
    max_endpoint_speed: float = 0.6
    max_endpoint_angular_speed: float = 1.5
    #: Null-space gain of diff IK pulling each arm towards its posture (0 = off) [1/s].
    joint_centering_gain: float = 0.0
    #: Null-space postures (s0 ... w2) per arm; ``None`` = the initial angles.
    left_posture: list[float] | None = None
    right_posture: list[float] | None = None
    #: PD gains of the arm joint actuators (SAP implicit PD), per joint: kp [Nm/rad], kd [Nms/rad].
    arm_kp: float = 1500.0
    arm_kd: float = 80.0
    gripper_kp: float = 2000.0
    gripper_kd: float = 40.0
    #: Maximum squeezing force of each finger pad [N] (the sheet's 20 N finger effort).
    gripper_force_limit: float = 20.0
    #: Reachability flags (``ik_status``, see ``controllers.ReachabilityMonitor``): the *commanded*
    #: endpoint further than these from the target ...
    unreachable_position_tol: float = 0.005
    unreachable_angle_tol_deg: float = 2.0
    #: ... for ``unreachable_after`` seconds while diff IK reports "stuck"/"no solution", or while
    #: the error shrank by less than the fraction ``unreachable_progress`` over that window.
    unreachable_after: float = 0.3
    unreachable_progress: float = 0.1
    #: "blocked": the command has converged but the *measured* endpoint stays further than these.
    blocked_position_tol: float = 0.01
    blocked_angle_tol_deg: float = 5.0


@dc.dataclass
class SimulatorSettings:
    """Mirrors the fields of ``pydrake.systems.analysis.SimulatorConfig`` that matter here."""

    target_realtime_rate: float = 0.0
    publish_every_time_step: bool = False


@dc.dataclass
class VisualizationConfig:
    enabled: bool = False
    #: Publish period of Meshcat (and of the recording) [s].
    publish_period: float = 0.04


@dc.dataclass
class LoggingConfig:
    rate_hz: float = 50.0


@dc.dataclass
class Scenario:
    """Everything needed to build a station."""

    plant: PlantConfig = dc.field(default_factory=PlantConfig)
    table: TableConfig = dc.field(default_factory=TableConfig)
    cubes: list[CubeConfig] = dc.field(default_factory=list)
    target_area: TargetAreaConfig | None = dc.field(default_factory=TargetAreaConfig)
    baxter: BaxterConfig = dc.field(default_factory=BaxterConfig)
    control: ControlConfig = dc.field(default_factory=ControlConfig)
    simulator: SimulatorSettings = dc.field(default_factory=SimulatorSettings)
    visualization: VisualizationConfig = dc.field(default_factory=VisualizationConfig)
    logging: LoggingConfig = dc.field(default_factory=LoggingConfig)

    def cube(self, name: str) -> CubeConfig:
        for c in self.cubes:
            if c.name == name:
                return c
        raise field_error(ScenarioError, "cubes[].name", name, f"no such cube; have {[c.name for c in self.cubes]}")

    def cube_center_z(self, cube: CubeConfig) -> float:
        """World z of a cube's centre when it rests on the table."""
        return self.table.height + 0.5 * cube.size[2]


# --------------------------------------------------------------------------------------------
# loading

def load_scenario(path_or_name: str | Path | Scenario | None = None) -> Scenario:
    """Load and validate a scenario: a path to a YAML file, a shipped name ("default"), or ``None``.

    A :class:`Scenario` passed in is validated and returned as is.
    """
    if isinstance(path_or_name, Scenario):
        return validate_scenario(path_or_name)
    if path_or_name is None:
        path_or_name = "default"
    path = Path(path_or_name)
    if path.suffix not in (".yaml", ".yml") and not path.exists():
        path = scenario_path(str(path_or_name))
    if not path.is_file():
        raise field_error(ScenarioError, "scenario", str(path_or_name), "no such file or shipped scenario")
    return scenario_from_yaml(path.read_text(), source=str(path))


def scenario_from_yaml(text: str, source: str = "<string>") -> Scenario:
    """Parse YAML text into a validated :class:`Scenario` (unknown keys are errors)."""
    from pydrake.common.yaml import yaml_load, yaml_load_typed

    try:
        raw = yaml_load(data=text) if text.strip() else {}
    except Exception as exc:  # noqa: BLE001 - any YAML syntax error
        raise ScenarioError(f"{source}: not valid YAML: {exc}") from None
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise field_error(ScenarioError, "scenario", raw, f"{source}: top level must be a mapping")
    _check_keys(raw, Scenario, "")
    try:
        scenario = yaml_load_typed(schema=Scenario, data=text) if raw else Scenario()
    except Exception as exc:  # noqa: BLE001 - Drake raises RuntimeError/TypeError/ValueError
        raise ScenarioError(f"{source}: {exc}") from None
    return validate_scenario(scenario)


def _check_keys(raw, schema, path: str) -> None:
    """Report unknown keys with their full path (Drake only names the last key)."""
    if not dc.is_dataclass(schema) or not isinstance(raw, dict):
        return
    fields = {f.name: f for f in dc.fields(schema)}
    for key, value in raw.items():
        where = f"{path}.{key}" if path else str(key)
        if key not in fields:
            raise field_error(ScenarioError, where, value, f"unknown key; allowed: {sorted(fields)}")
        annotation = fields[key].type
        sub = _dataclass_of(annotation)
        if sub is None:
            _check_leaf(value, annotation, where)
            continue
        if typing.get_origin(annotation) is list:
            if not isinstance(value, list):
                raise field_error(ScenarioError, where, value, f"must be a list of mappings ({sub.__name__})")
            for i, item in enumerate(value):
                if not isinstance(item, dict):
                    raise field_error(ScenarioError, f"{where}[{i}]", item, f"must be a mapping ({sub.__name__})")
                _check_keys(item, sub, f"{where}[{i}]")
        elif value is None and _optional(annotation):
            continue
        elif not isinstance(value, dict):
            what = "null" if value is None else type(value).__name__
            raise field_error(ScenarioError, where, value, f"must be a mapping ({sub.__name__}), not {what}")
        else:
            _check_keys(value, sub, where)


def _optional(annotation) -> bool:
    return typing.get_origin(annotation) in (typing.Union, types.UnionType) and type(None) in typing.get_args(annotation)


def _is_number(value) -> bool:
    """A YAML scalar that the typed load turns into a float.

    The untyped ``yaml_load`` follows YAML 1.1, where ``5.0e6`` (no sign after the ``e``) is a
    *string*; ``yaml_load_typed`` reads it as the float the schema asks for, so accept any string
    that parses as a float here.
    """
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
    """Name the field of a wrongly typed number or list of numbers (Drake names neither)."""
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


def _dataclass_of(annotation):
    """The dataclass inside an annotation such as ``list[CubeConfig]`` or ``Optional[X]``."""
    if dc.is_dataclass(annotation):
        return annotation
    for arg in typing.get_args(annotation):
        found = _dataclass_of(arg)
        if found is not None:
            return found
    return None


# --------------------------------------------------------------------------------------------
# validation (drake_dmp.station.validation; imported late: it reads the dataclasses' constants)

def validate_scenario(s: Scenario) -> Scenario:
    """Check a scenario's values; raise :class:`ScenarioError` naming the first bad field.

    See :mod:`drake_dmp.station.validation` for what is checked (types, signs, bounds, joint limits,
    jaw range, cubes and target on the table and within the measured reach of an active arm).
    """
    if not isinstance(s, Scenario):
        raise field_error(ScenarioError, "scenario", type(s).__name__, "must be a Scenario")
    for f in dc.fields(Scenario):
        value = getattr(s, f.name)
        sub = _dataclass_of(f.type)
        if f.name == "cubes":
            if not isinstance(value, list) or not all(isinstance(c, CubeConfig) for c in value):
                raise field_error(ScenarioError, "cubes", value, "must be a list of CubeConfig")
        elif value is None and f.name == "target_area":
            continue
        elif sub is not None and not isinstance(value, sub):
            raise field_error(ScenarioError, f.name, value, f"must be a {sub.__name__}")
    from .validation import validate_scenario as _validate

    return _validate(s)
