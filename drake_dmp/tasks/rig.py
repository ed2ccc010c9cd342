"""A task's simulation: Baxter, table and cubes with contact, one arm on differential IK.

:func:`build_rig` assembles the plant from the station's parts (``station.baxter.add_baxter``,
``station.scene.add_scene``) with the task-layer controller of ``control.py``; :meth:`Rig.run`
simulates and samples a :class:`RunLog` (endpoint pose, arm angles, cube poses, contacts) at a fixed
rate.  The arms' gravity is compensated (as Baxter's own controller does) by disabling gravity on
the robot's model instance, so the PD actuators only have to track the diff-IK command.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from ..station.baxter import add_baxter, named_pose
from ..station.scene import add_scene, filter_scene_collisions, plant_config, set_cube_poses
from .control import ArmDiffIK, GripperSchedule, Shove, TrackingError

log = logging.getLogger(__name__)

#: Null-space posture of diff IK per arm: elbow raised and out, so that reaching across the front
#: of the table does not swing the upper arm into the torso (found by checking IK solutions over
#: the table for collisions with torso and screen).
POSTURE = {"right": np.array([0.6, -0.8, 0.8, 1.8, -0.6, 0.8, 2.0]),
           "left": np.array([-0.6, -0.8, -0.8, 1.8, 0.6, 0.8, -2.0])}


@dataclass
class RunLog:
    """Sampled at ``rate_hz``: ``t`` (T,), ``X_WE`` (T, 4, 4), ``q`` (T, 7), cube poses (T, 4, 4) by name."""

    t: np.ndarray
    X_WE: np.ndarray
    q: np.ndarray
    cubes: dict[str, np.ndarray]
    contacts: set = field(default_factory=set)
    wall_seconds: float = 0.0
    q_commanded: np.ndarray | None = None

    @property
    def positions(self) -> np.ndarray:
        return self.X_WE[:, :3, 3]

    @property
    def orientations(self) -> np.ndarray:
        return self.X_WE[:, :3, :3]

    def resampled(self, dt: float):
        """(t, p, R) at a step ``dt`` (the thesis's 50 ms) by picking the nearest samples."""
        ts = np.arange(self.t[0], self.t[-1] + 1e-9, dt)
        k = np.clip(np.searchsorted(self.t, ts - 1e-9), 0, len(self.t) - 1)
        return ts, self.positions[k], self.orientations[k]


@dataclass
class Rig:
    diagram: object
    plant: object
    baxter: object
    scene: object
    controller: ArmDiffIK
    side: str
    scenario: object
    meshcat: object = None

    def endpoint_pose(self, q_arm) -> RigidTransform:
        return self.controller.endpoint_pose(q_arm)

    def solve_ik(self, X_WE: RigidTransform, q0, iterations: int = 400, tol: float = 1e-5) -> np.ndarray:
        """Arm angles placing the endpoint at ``X_WE`` (diff-IK iterations from ``q0``, inside limits)."""
        q = np.asarray(q0, dtype=float)
        for _ in range(iterations):
            q_new = self.controller.step(q, X_WE, 0.05)
            if np.max(np.abs(q_new - q)) < tol:
                break
            q = q_new
        return q

    def run(self, duration: float, q_arm0=None, rate_hz: float = 50.0, record=None) -> RunLog:
        """Simulate ``duration`` seconds from the arm angles ``q_arm0`` (default: the scenario's pose)."""
        ctx = self.diagram.CreateDefaultContext()
        plant_ctx = self.plant.GetMyMutableContextFromRoot(ctx)
        q0 = named_pose(self.scenario.baxter.initial_pose)
        for s, q in q0.items():
            self.baxter.set_arm_positions(plant_ctx, s, q)
        if q_arm0 is not None:
            self.baxter.set_arm_positions(plant_ctx, self.side, q_arm0)
            c_ctx = self.controller.GetMyMutableContextFromRoot(ctx)
            c_ctx.get_mutable_discrete_state(0).SetFromVector(np.asarray(q_arm0, dtype=float))
        set_cube_poses(self.plant, plant_ctx, self.scenario, self.scene)
        sim = Simulator(self.diagram, ctx)
        sim.Initialize()
        frame = self.baxter.gripper_frame(self.side)
        world = self.plant.world_frame()
        idx = self.baxter.arm_position_indices(self.side)
        bodies = self.scene.cube_bodies
        ts, X, qs, qc, cubes, contacts = [], [], [], [], {n: [] for n in bodies}, set()
        c_ctx = self.controller.GetMyContextFromRoot(ctx)
        inspector = None
        n = round(duration * rate_hz)
        wall = time.perf_counter()
        if record is not None:
            record.StartRecording()
        for k in range(n + 1):
            t = k / rate_hz
            if k:
                sim.AdvanceTo(t)
            ts.append(t)
            X.append(self.plant.CalcRelativeTransform(plant_ctx, world, frame).GetAsMatrix4())
            qs.append(self.plant.GetPositions(plant_ctx)[idx])
            qc.append(c_ctx.get_discrete_state(0).value().copy())
            for name, body in bodies.items():
                cubes[name].append(self.plant.EvalBodyPoseInWorld(plant_ctx, body).GetAsMatrix4())
            if k % 5 == 0:
                inspector = inspector or _inspector(self.plant, ctx)
                contacts |= _contact_pairs(self.plant, plant_ctx, inspector)
        wall = time.perf_counter() - wall
        if record is not None:
            record.StopRecording()
            record.PublishRecording()
        return RunLog(np.array(ts), np.array(X), np.array(qs), {k: np.array(v) for k, v in cubes.items()},
                      contacts, wall, np.array(qc))


def _inspector(plant, root_ctx):
    return plant.get_geometry_query_input_port().Eval(plant.GetMyContextFromRoot(root_ctx)).inspector()


def _contact_pairs(plant, plant_ctx, inspector) -> set:
    """Body-name pairs in contact now (point pairs and hydroelastic surfaces)."""
    res = plant.get_contact_results_output_port().Eval(plant_ctx)
    pairs = set()

    def name(body):
        if body is None:
            return "world"
        return plant.GetModelInstanceName(body.model_instance()) if body.name() == "cube" else body.name()

    for i in range(res.num_point_pair_contacts()):
        info = res.point_pair_contact_info(i)
        pairs.add((name(plant.get_body(info.bodyA_index())), name(plant.get_body(info.bodyB_index()))))
    for i in range(res.num_hydroelastic_contacts()):
        s = res.hydroelastic_contact_info(i).contact_surface()
        pairs.add((name(plant.GetBodyFromFrameId(inspector.GetFrameId(s.id_M()))),
                   name(plant.GetBodyFromFrameId(inspector.GetFrameId(s.id_N())))))
    return pairs


def build_rig(scenario, side: str, command_system, gripper=None, shove=None, meshcat=None,
              q_initial=None, coupling: bool = False) -> Rig:
    """Baxter + scene with arm ``side`` tracking ``command_system``'s ``X_WE`` output.

    ``gripper`` is ``(times, widths)`` or ``None`` (held closed for pushing); ``shove`` is
    ``(body_name, force_W, t0, t1)``; ``q_initial`` the 7 angles of the active arm at t = 0.
    """
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(plant_config(scenario), builder)
    baxter = add_baxter(plant)
    scene = add_scene(plant, scenario)
    kp, kd = scenario.control.arm_kp, scenario.control.arm_kd
    for name in baxter.actuated_joint_names:
        index = plant.GetJointActuatorByName(f"{name}_motor", baxter.model_instance).index()
        act = plant.get_mutable_joint_actuator(index)
        finger = "finger" in act.joint().name()
        act.set_controller_gains(PdControllerGains(p=scenario.control.gripper_kp if finger else kp,
                                                   d=scenario.control.gripper_kd if finger else kd))
    plant.set_gravity_enabled(baxter.model_instance, False)
    plant.Finalize()
    filter_scene_collisions(scene_graph, scene, scenario.plant.contact_model)
    q0 = {s: np.asarray(q, dtype=float) for s, q in named_pose(scenario.baxter.initial_pose).items()}
    if q_initial is not None:
        q0[side] = np.asarray(q_initial, dtype=float)
    ctrl = builder.AddSystem(ArmDiffIK(plant, baxter, side, q0, period=scenario.control.diff_ik_period,
                                       velocity_scale=scenario.control.velocity_limit_scale,
                                       max_speed=scenario.control.max_endpoint_speed,
                                       max_angular_speed=scenario.control.max_endpoint_angular_speed,
                                       posture=POSTURE[side]))
    builder.Connect(ctrl.get_output_port(0), plant.get_desired_state_input_port(baxter.model_instance))
    cmd = builder.AddSystem(command_system)
    builder.Connect(cmd.GetOutputPort(_pose_port_name(cmd)), ctrl.X_port)
    closed = baxter.jaw_gap_range(side)[0]
    grip = builder.AddSystem(GripperSchedule(*gripper) if gripper else ConstantVectorSource([closed]))
    builder.Connect(grip.get_output_port(0), ctrl.gripper_port)
    if cmd.HasInputPort("dmp.coupling") and coupling:
        err = builder.AddSystem(TrackingError(plant, baxter, side))
        builder.Connect(plant.get_state_output_port(baxter.model_instance), err.state_port)
        builder.Connect(cmd.GetOutputPort("dmp.pose"), err.X_port)
        builder.Connect(err.get_output_port(0), cmd.GetInputPort("dmp.coupling"))
    if shove is not None:
        body, f, t0, t1 = shove
        s = builder.AddSystem(Shove(plant.GetBodyByName(body, baxter.model_instance), f, t0, t1))
        builder.Connect(s.get_output_port(0), plant.get_applied_spatial_force_input_port())
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role

        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat,
                                       MeshcatVisualizerParams(role=Role.kIllustration,
                                                               publish_period=scenario.visualization.publish_period))
    diagram = builder.Build()
    ctrl_in_diagram = ctrl
    return Rig(diagram, plant, baxter, scene, ctrl_in_diagram, side, scenario, meshcat)


def _pose_port_name(system) -> str:
    for name in ("X_WE", "dmp.pose", "pose"):
        if system.HasOutputPort(name):
            return name
    return system.get_output_port(0).get_name()
