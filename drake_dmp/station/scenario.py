"""The scenario of the Baxter station: one dataclass loaded from YAML, in the style of Drake's
``examples/hardware_sim``.

A :class:`Scenario` holds Drake's own configuration types (``MultibodyPlantConfig``,
``SimulatorConfig``, ``VisualizationConfig``) beside our scene (table, cubes, target area, Baxter,
control, logging).  :func:`load_scenario` reads a file with ``yaml_load_typed``, then an override
text on top of it (``defaults=``), and validates the result once
(:func:`~drake_dmp.station.validation.validate_scenario`).  A task's perturbation is such an
override (:func:`placement_overrides`, :func:`obstacle_overrides`, :func:`apply_overrides`).

Frames: world W is the floor, x forward from Baxter's face, y to its left, z up; Baxter's ``base``
is welded at (0, 0, ``baxter.base_height``).  Cubes are placed *on the table*: the centre xy and a
yaw about z; the height follows from the table top.  Obstacles (boxes, cylinders) stand on the
table the same way, welded to the world.
"""

import copy
import dataclasses as dc
from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed, yaml_load, yaml_load_typed
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import SimulatorConfig
from pydrake.visualization import VisualizationConfig

from ..errors import ScenarioError, field_error
from ..paths import scenario_path
from .validation import check_keys, validate_scenario

#: The thesis's cube (section 3.2), stored as (x length, y width, z height) [m].
THESIS_CUBE_SIZE = (0.045, 0.028, 0.045)


def _plant_config() -> MultibodyPlantConfig:
    return MultibodyPlantConfig(time_step=0.01, discrete_contact_approximation="lagged",
                                contact_model="hydroelastic_with_fallback", contact_surface_representation="polygon")


def _visualization_config() -> VisualizationConfig:
    """Meshcat only when asked for; no proximity, contact or inertia layers in the replays."""
    return VisualizationConfig(publish_period=0.04, publish_proximity=False, publish_contacts=False,
                               publish_inertia=False, enable_meshcat_creation=False)


@dc.dataclass
class ContactConfig:
    """Our contact parameters of the scene geometry (the plant's contact model is ``plant.contact_model``).

    With ``hydroelastic_with_fallback`` cubes and finger pads are compliant hydroelastic boxes;
    with ``point`` each cube touches the table through spheres at its eight corners.
    """

    #: Hydroelastic modulus of cubes and finger pads [Pa].
    hydroelastic_modulus: float = 5.0e6
    #: A rigid hydroelastic table top (True) or a compliant one.
    rigid_table: bool = True
    #: Hunt-Crossley dissipation [s/m] of all station contact.
    hunt_crossley_dissipation: float = 5.0
    #: Point-contact stiffness [N/m] of the corner spheres.
    point_stiffness: float = 2.0e4
    #: Radius of the corner spheres of a point-contact cube [m].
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
class ObstacleConfig:
    """A rigid obstacle standing on the table, fixed to the world (collision and visual geometry).

    ``shape`` is ``box`` (``size`` = x, y, z extents) or ``cylinder`` (``size`` = radius, height);
    its bottom rests on the table top at ``xy``, turned by ``yaw_deg`` about z.
    """

    name: str = "obstacle"
    shape: str = "box"
    size: list[float] = dc.field(default_factory=lambda: [0.06, 0.06, 0.15])
    xy: list[float] = dc.field(default_factory=lambda: [0.65, 0.0])
    yaw_deg: float = 0.0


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
    #: Named pose (zero/neutral/untucked/tucked) of both arms, unless ``<side>_q`` gives angles.
    initial_pose: str = "neutral"
    left_q: list[float] | None = None
    right_q: list[float] | None = None
    #: Arms driven by differential IK; the others (and the head) are held still.
    active_arms: list[str] = dc.field(default_factory=lambda: ["left", "right"])
    #: Initial gripper opening (inner jaw gap) [m]; ``None`` = fully open.
    initial_gripper_width: float | None = None


@dc.dataclass
class ControlConfig:
    """Differential IK, joint-level PD and the reachability monitor's tolerances."""

    diff_ik_period: float = 0.01
    #: Scale on the model's joint velocity limits used by diff IK (0, 1].
    velocity_limit_scale: float = 0.5
    #: Endpoint speed limits of diff IK [m/s] and [rad/s].
    max_endpoint_speed: float = 0.6
    max_endpoint_angular_speed: float = 1.5
    #: Null-space gain of diff IK pulling each arm towards its posture (0 = off) [1/s].
    joint_centering_gain: float = 0.0
    #: Null-space postures (s0 ... w2) per arm; ``None`` = the initial angles.
    left_posture: list[float] | None = None
    right_posture: list[float] | None = None
    #: PD gains of the arm and finger actuators: kp [Nm/rad], kd [Nms/rad].
    arm_kp: float = 1500.0
    arm_kd: float = 80.0
    gripper_kp: float = 2000.0
    gripper_kd: float = 40.0
    #: Maximum squeezing force of each finger pad [N].
    gripper_force_limit: float = 20.0
    #: ``ik_status`` "unreachable": the command further than these from the target ...
    unreachable_position_tol: float = 0.005
    unreachable_angle_tol_deg: float = 2.0
    #: ... for ``unreachable_after`` s while diff IK is stuck, or progressing by less than this fraction.
    unreachable_after: float = 0.3
    unreachable_progress: float = 0.1
    #: ``ik_status`` "blocked": the measured endpoint further than these from the converged command.
    blocked_position_tol: float = 0.01
    blocked_angle_tol_deg: float = 5.0


@dc.dataclass
class LoggingConfig:
    rate_hz: float = 50.0


@dc.dataclass
class Scenario:
    """Everything needed to build and simulate a station."""

    plant: MultibodyPlantConfig = dc.field(default_factory=_plant_config)
    contact: ContactConfig = dc.field(default_factory=ContactConfig)
    table: TableConfig = dc.field(default_factory=TableConfig)
    cubes: list[CubeConfig] = dc.field(default_factory=list)
    target_area: TargetAreaConfig | None = dc.field(default_factory=TargetAreaConfig)
    obstacles: list[ObstacleConfig] = dc.field(default_factory=list)
    baxter: BaxterConfig = dc.field(default_factory=BaxterConfig)
    control: ControlConfig = dc.field(default_factory=ControlConfig)
    simulator: SimulatorConfig = dc.field(default_factory=SimulatorConfig)
    visualization: VisualizationConfig = dc.field(default_factory=_visualization_config)
    logging: LoggingConfig = dc.field(default_factory=LoggingConfig)

    def cube(self, name: str) -> CubeConfig:
        for c in self.cubes:
            if c.name == name:
                return c
        raise field_error(ScenarioError, "cubes[].name", name, f"no such cube; have {[c.name for c in self.cubes]}")

    def obstacle_height(self, obstacle: ObstacleConfig) -> float:
        """Height [m] of an obstacle (``size[2]`` of a box, ``size[1]`` of a cylinder)."""
        return float(obstacle.size[2] if obstacle.shape == "box" else obstacle.size[1])

    def cube_center_z(self, cube: CubeConfig) -> float:
        """World z of a cube's centre when it rests on the table."""
        return self.table.height + 0.5 * cube.size[2]


def load_scenario(filename: str | Path | None = None, *, scenario_name: str | None = None,
                  overrides: str | None = None) -> Scenario:
    """Load a scenario file, apply an override text on top of it, and validate the result.

    Parameters
    ----------
    filename
        A YAML file, or the name of a shipped scenario (``"default"``, ``"one_cube"``);
        ``None`` is ``"default"``.
    scenario_name
        The top-level key of the scenario inside ``filename``, for files holding several.
    overrides
        YAML text whose keys replace the file's (nested mappings merge, lists are replaced).

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    ScenarioError
        Naming the offending field, e.g. ``cubes[1].size=[0.045, -0.028, 0.045]: sizes must be positive``.
    """
    path = _scenario_file("default" if filename is None else filename)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise field_error(ScenarioError, "scenario", str(path),
                          f"not a UTF-8 text YAML file ({exc.reason} at byte {exc.start})") from None
    base = _load_text(text, Scenario(), str(path), scenario_name, check=overrides is None)
    return base if overrides is None else apply_overrides(base, overrides, source="overrides")


def as_scenario(scenario: "Scenario | str | Path | None") -> Scenario:
    """``scenario`` itself, or the scenario file or shipped name it names, loaded."""
    return scenario if isinstance(scenario, Scenario) else load_scenario(scenario)


def scenario_from_yaml(text: str, source: str = "<string>") -> Scenario:
    """Parse YAML text into a validated :class:`Scenario` (defaults for every key it omits)."""
    return _load_text(text, Scenario(), source)


def apply_overrides(scenario: Scenario, overrides: str, *, check_target: bool = True,
                    source: str = "overrides") -> Scenario:
    """``scenario`` with the keys of the YAML text ``overrides`` replaced, validated.

    ``check_target=False`` accepts a target area off the table or out of reach (the tasks judge
    against it; the station only draws it).
    """
    return _load_text(overrides, scenario, source, check_target=check_target)


def placement_overrides(scenario: Scenario, cubes_xy=None, target_xy=None) -> str:
    """The override text that moves the first cubes to ``cubes_xy`` and the target area to ``target_xy``."""
    cubes = [dc.replace(c) for c in scenario.cubes]
    if cubes_xy:
        if len(cubes_xy) > len(cubes):
            raise field_error(ScenarioError, "cube_xy", [list(c) for c in cubes_xy],
                              f"{len(cubes_xy)} positions for {len(cubes)} cube(s)")
        for c, xy in zip(cubes, cubes_xy):
            c.xy = [float(xy[0]), float(xy[1])]
    target = scenario.target_area
    if target_xy is not None:
        target = dc.replace(target or TargetAreaConfig(), xy=[float(target_xy[0]), float(target_xy[1])])
    return yaml_dump_typed(_Placement(cubes, target))


def obstacle_overrides(scenario: Scenario, obstacles) -> str:
    """The override text that adds ``obstacles`` (``ObstacleConfig`` values) to the scenario's own."""
    return yaml_dump_typed(_Obstacles(list(scenario.obstacles) + [dc.replace(o) for o in obstacles]))


def box_obstacles(boxes, prefix: str = "box") -> list[ObstacleConfig]:
    """Boxes ``(x, y, sx, sy, sz)`` standing on the table, named ``<prefix>_0``, ``<prefix>_1`` ..."""
    return [ObstacleConfig(name=f"{prefix}_{i}", shape="box", size=[float(v) for v in b[2:5]],
                           xy=[float(b[0]), float(b[1])]) for i, b in enumerate(boxes)]


@dc.dataclass
class _Obstacles:
    """The part of a scenario an obstacle override writes."""

    obstacles: list[ObstacleConfig] = dc.field(default_factory=list)


@dc.dataclass
class _Placement:
    """The part of a scenario a placement override writes."""

    cubes: list[CubeConfig] = dc.field(default_factory=list)
    target_area: TargetAreaConfig | None = None


def _scenario_file(filename: str | Path) -> Path:
    path = Path(filename)
    if path.suffix not in (".yaml", ".yml") and not path.exists():
        path = scenario_path(str(filename))
    if not path.is_file():
        raise field_error(ScenarioError, "scenario", str(filename), "no such file or shipped scenario")
    return path


def _one_line(exc: Exception) -> str:
    """The YAML parsers' messages span several lines (the excerpt and a caret): fold them."""
    return " ".join(str(exc).split())


def _load_text(text: str, defaults: Scenario, source: str, scenario_name: str | None = None,
               check: bool = True, check_target: bool = True) -> Scenario:
    """``yaml_load_typed`` of ``text`` over ``defaults``, after naming unknown keys and bad types
    by their full path (Drake names only the last key)."""
    try:
        raw = yaml_load(data=text) if text.strip() else {}
    except Exception as exc:  # noqa: BLE001 - any YAML syntax error
        raise ScenarioError(f"{source}: not valid YAML: {_one_line(exc)}") from None
    if scenario_name is not None:
        if not isinstance(raw, dict) or scenario_name not in raw:
            raise field_error(ScenarioError, "scenario_name", scenario_name, f"{source}: no such top-level key")
        raw = raw[scenario_name]
    raw = {} if raw is None else raw
    if not isinstance(raw, dict):
        raise field_error(ScenarioError, "scenario", raw, f"{source}: top level must be a mapping")
    check_keys(raw, Scenario)
    try:
        scenario = (yaml_load_typed(schema=Scenario, data=text, child_name=scenario_name, defaults=defaults)
                    if raw else copy.deepcopy(defaults))
    except Exception as exc:  # noqa: BLE001 - Drake raises RuntimeError/TypeError/ValueError
        raise ScenarioError(f"{source}: {_one_line(exc)}") from None
    return validate_scenario(scenario, check_target=check_target) if check else scenario
