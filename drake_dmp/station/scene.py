"""The scene around Baxter: a table, free cubes and rigid obstacles on it, a visual-only target area.

Contact follows ``plant.contact_model``: with ``hydroelastic_with_fallback`` cubes and finger pads
are compliant hydroelastic, the table top rigid (``contact.rigid_table``) or compliant, and
Baxter's links fall back to point contact; with ``point`` each cube touches the table through
eight small corner spheres (box-on-box point contact rocks between corners) and keeps its box,
filtered against the table, for the fingers and the other cubes.  Static geometry is registered
on the world body, so it costs no DOFs.  The measured comparison of the options is in
``docs/decisions.md``.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddContactMaterial,
    AddRigidHydroelasticProperties,
    Box,
    CollisionFilterDeclaration,
    Cylinder,
    GeometrySet,
    ProximityProperties,
    RoleAssign,
    Sphere,
)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import RigidBody, SpatialInertia

from .facts import SIDES
from .scenario import CubeConfig, ObstacleConfig, Scenario

#: Illustration colours (RGBA).
WOOD = np.array([0.60, 0.42, 0.24, 1.0])
TARGET_GREEN = np.array([0.20, 0.75, 0.25, 1.0])
OBSTACLE_ORANGE = np.array([0.95, 0.50, 0.05, 1.0])
#: Model instance of the obstacles; each is a body ``obstacle_<name>`` welded to the world, so
#: contacts name it (world-fixed geometry would be labelled ``world``, like the table).
OBSTACLES_INSTANCE = "obstacles"
OBSTACLE_PREFIX = "obstacle_"
OBSTACLE_FRICTION = 0.6

#: Thickness of the target area's marking [m] and its lift above the table (avoids z-fighting).
TARGET_THICKNESS = 0.001


def proximity(scenario: Scenario, friction: float, compliant: bool, size: float,
              rigid: bool = False) -> ProximityProperties:
    """Contact properties of one station geometry (``rigid``: rigid hydroelastic instead of compliant).

    ``size`` is the geometry's smallest dimension; it sets the hydroelastic resolution hint (used by
    meshed shapes; boxes have a fixed mesh) so the pressure field has a few elements across it.
    """
    contact, hydroelastic = scenario.contact, scenario.plant.contact_model != "point"
    props = ProximityProperties()
    AddContactMaterial(dissipation=contact.hunt_crossley_dissipation,
                       point_stiffness=contact.point_stiffness,
                       friction=CoulombFriction(friction, friction), properties=props)
    if rigid and hydroelastic:
        AddRigidHydroelasticProperties(resolution_hint=0.5 * size, properties=props)
    elif compliant and hydroelastic:
        AddCompliantHydroelasticProperties(resolution_hint=0.25 * size,
                                           hydroelastic_modulus=contact.hydroelastic_modulus,
                                           properties=props)
    return props


@dc.dataclass
class SceneHandles:
    """What the scene added to the plant."""

    cube_bodies: dict[str, RigidBody]
    table_geometry: object
    #: Geometries of each cube that touch the table (the box, or the corner spheres).
    cube_geometries: dict[str, list]
    #: The box geometry of each cube (touches fingers and other cubes).
    cube_boxes: dict[str, list]
    #: The collision geometry of each obstacle, by obstacle name.
    obstacle_geometries: dict[str, object] = dc.field(default_factory=dict)


def table_top_pose(scenario: Scenario) -> RigidTransform:
    """Pose X_WT of the table-top frame: centre of the top surface."""
    t = scenario.table
    return RigidTransform([t.xy[0], t.xy[1], t.height])


def cube_initial_pose(scenario: Scenario, cube: CubeConfig) -> RigidTransform:
    """X_WC of a cube resting on the table at its scenario xy and yaw."""
    return RigidTransform(RollPitchYaw(0, 0, math.radians(cube.yaw_deg)),
                          [cube.xy[0], cube.xy[1], scenario.cube_center_z(cube)])


def add_table(plant: MultibodyPlant, scenario: Scenario):
    """The table top (collision + visual) and four visual legs, fixed to the world."""
    t, world = scenario.table, plant.world_body()
    top = Box(t.size[0], t.size[1], t.thickness)
    X_WTop = RigidTransform([t.xy[0], t.xy[1], t.height - 0.5 * t.thickness])
    gid = plant.RegisterCollisionGeometry(world, X_WTop, top, "table_top",
                                          proximity(scenario, t.friction, True, t.thickness,
                                                    rigid=scenario.contact.rigid_table))
    plant.RegisterVisualGeometry(world, X_WTop, top, "table_top_visual", WOOD)
    leg_h, leg_w = t.height - t.thickness, 0.05
    for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        x = t.xy[0] + sx * (0.5 * t.size[0] - leg_w)
        y = t.xy[1] + sy * (0.5 * t.size[1] - leg_w)
        plant.RegisterVisualGeometry(world, RigidTransform([x, y, 0.5 * leg_h]), Box(leg_w, leg_w, leg_h),
                                     f"table_leg_{i}", 0.8 * WOOD + np.array([0, 0, 0, 0.2]))
    return gid


def add_target_area(plant: MultibodyPlant, scenario: Scenario) -> None:
    """A thin green square on the table: visual only, it never collides."""
    a = scenario.target_area
    if a is None:
        return
    X_WA = RigidTransform([a.xy[0], a.xy[1], scenario.table.height + 0.5 * TARGET_THICKNESS + 1e-4])
    plant.RegisterVisualGeometry(plant.world_body(), X_WA, Box(a.size[0], a.size[1], TARGET_THICKNESS),
                                 "target_area", TARGET_GREEN)


def add_cube(plant: MultibodyPlant, scenario: Scenario, cube: CubeConfig) -> tuple[RigidBody, list, list]:
    """A free cube in its own model instance ``cube_<name>``; returns (body, table-touching ids, box ids)."""
    instance = plant.AddModelInstance(f"cube_{cube.name}")
    sx, sy, sz = cube.size
    body = plant.AddRigidBody("cube", instance, SpatialInertia.SolidBoxWithMass(cube.mass, sx, sy, sz))
    shape = Box(sx, sy, sz)
    box_id = plant.RegisterCollisionGeometry(body, RigidTransform(), shape, "cube_box",
                                             proximity(scenario, cube.friction, True, min(cube.size)))
    plant.RegisterVisualGeometry(body, RigidTransform(), shape, "cube_visual", np.asarray(cube.color))
    if scenario.plant.contact_model != "point":
        return body, [box_id], [box_id]
    r = scenario.contact.corner_sphere_radius
    spheres = []
    for i, (ix, iy, iz) in enumerate(np.ndindex(2, 2, 2)):
        p = [(2 * ix - 1) * (0.5 * sx - r), (2 * iy - 1) * (0.5 * sy - r), (2 * iz - 1) * (0.5 * sz - r)]
        spheres.append(plant.RegisterCollisionGeometry(body, RigidTransform(p), Sphere(r), f"corner_{i}",
                                                       proximity(scenario, cube.friction, False, r)))
    return body, spheres, [box_id]


def obstacle_body_name(name: str) -> str:
    """The plant body (and contact label) of the scenario obstacle ``name``."""
    return OBSTACLE_PREFIX + name


def add_obstacle(plant: MultibodyPlant, scenario: Scenario, obstacle: ObstacleConfig, instance):
    """A rigid obstacle standing on the table: a body welded to the world; returns its collision id."""
    height = scenario.obstacle_height(obstacle)
    shape = Box(*obstacle.size) if obstacle.shape == "box" else Cylinder(obstacle.size[0], obstacle.size[1])
    body = plant.AddRigidBody(obstacle_body_name(obstacle.name), instance,
                              SpatialInertia.SolidBoxWithMass(1.0, 0.05, 0.05, 0.05))
    X_WO = RigidTransform(RollPitchYaw(0, 0, math.radians(obstacle.yaw_deg)),
                          [obstacle.xy[0], obstacle.xy[1], scenario.table.height + 0.5 * height])
    plant.WeldFrames(plant.world_frame(), body.body_frame(), X_WO)
    gid = plant.RegisterCollisionGeometry(body, RigidTransform(), shape, "obstacle",
                                          proximity(scenario, OBSTACLE_FRICTION, True, min(obstacle.size), rigid=True))
    plant.RegisterVisualGeometry(body, RigidTransform(), shape, "obstacle_visual", OBSTACLE_ORANGE)
    return gid


def add_scene(plant: MultibodyPlant, scenario: Scenario) -> SceneHandles:
    """Add table, target area, cubes and obstacles to an unfinalized plant."""
    table_id = add_table(plant, scenario)
    add_target_area(plant, scenario)
    bodies, touching, boxes = {}, {}, {}
    for cube in scenario.cubes:
        bodies[cube.name], touching[cube.name], boxes[cube.name] = add_cube(plant, scenario, cube)
    obstacles = {}
    if scenario.obstacles:
        instance = plant.AddModelInstance(OBSTACLES_INSTANCE)
        obstacles = {o.name: add_obstacle(plant, scenario, o, instance) for o in scenario.obstacles}
    return SceneHandles(bodies, table_id, touching, boxes, obstacles)


def filter_scene_collisions(scene_graph, handles: SceneHandles, contact_model: str) -> None:
    """With point contact the cube boxes must not touch the table (their corner spheres do)."""
    if contact_model != "point":
        return
    manager = scene_graph.collision_filter_manager()
    for ids in handles.cube_boxes.values():
        manager.Apply(CollisionFilterDeclaration().ExcludeBetween(GeometrySet(ids),
                                                                  GeometrySet(handles.table_geometry)))


#: Friction of the gripper's finger pads (rubber-like; the model gives none).
PAD_FRICTION = 1.0


def finger_pad_geometries(plant: MultibodyPlant, baxter) -> list:
    """Collision geometries of the four finger tips (the pads that touch a grasped cube)."""
    ids = []
    for side in SIDES:
        for finger in ("l", "r"):
            body = plant.GetBodyByName(f"{side[0]}_gripper_{finger}_finger_tip", baxter.model_instance)
            ids += list(plant.GetCollisionGeometriesForBody(body))
    return ids


def configure_finger_pads(plant: MultibodyPlant, scene_graph, baxter, scenario: Scenario) -> None:
    """Give the finger pads rubber-like friction and, with hydroelastic contact, compliant pads.

    The model's geometries carry no contact properties; a grasp is a face-on-face contact, which
    point contact resolves with a single point, so the pads are made compliant hydroelastic (a
    pressure patch) in the hydroelastic option.  Replaced in SceneGraph after Finalize().
    """
    inspector = scene_graph.model_inspector()
    for gid in finger_pad_geometries(plant, baxter):
        shape = inspector.GetShape(gid)
        size = min(shape.size()) if isinstance(shape, Box) else 2.0 * getattr(shape, "radius", lambda: 0.004)()
        props = proximity(scenario, PAD_FRICTION, True, size)
        scene_graph.AssignRole(plant.get_source_id(), gid, props, RoleAssign.kReplace)


def set_cube_poses(plant: MultibodyPlant, plant_context, scenario: Scenario, handles: SceneHandles,
                   poses: dict[str, RigidTransform] | None = None) -> None:
    """Put each cube at its pose (default: resting on the table at its scenario pose), at rest."""
    poses = poses or {}
    for cube in scenario.cubes:
        body = handles.cube_bodies[cube.name]
        plant.SetFreeBodyPose(plant_context, body, poses.get(cube.name, cube_initial_pose(scenario, cube)))
        plant.SetFreeBodySpatialVelocity(plant_context, body, SpatialVelocity(np.zeros(3), np.zeros(3)))
