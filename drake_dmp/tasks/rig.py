"""A task's simulation: the Baxter station with one arm driven by a pose source.

:func:`build_rig` adds the station to a builder and wires a pose source (the operator's signal,
a numpy rollout or a DMP Diagram's ``dmp.pose``) into ``baxter.<side>.X_WE_desired``, a gripper
schedule into ``baxter.<side>.gripper_width``, optionally the phase-stopping coupling, the
obstacle coupling, a moving goal into ``dmp.goal`` and an external shove, the station's logger
(contacts every 5th sample) and, with obstacles in the scene, a clearance monitor.
:meth:`Rig.run` simulates with the scenario's ``simulator`` config and returns a :class:`TaskLog`.

Unless the scenario sets its own, the rig uses :data:`POSTURE` (elbow raised and out) as diff
IK's null-space posture with a joint-centering gain: with the initial angles as posture the right
elbow meets the torso when reaching across the front of the table.
"""

from __future__ import annotations

import dataclasses as dc
import logging
import time
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder

from ..dmp.trajectory import PoseTrajectory
from ..station.builder import add_station, make_simulator
from ..station.camera import frame_station
from ..station.ik import solve_arm_ik
from ..station.logs import add_station_logger
from ..station.obstacles import ObstacleCoupling, add_clearance_monitor, body_geometries, tool_bodies
from ..station.video_camera import add_video_camera
from .control import GripperSchedule, Shove, TrackingError

log = logging.getLogger(__name__)

#: Null-space posture of diff IK per arm (IK solutions over the table clear of torso and screen).
POSTURE = {"right": [0.6, -0.8, 0.8, 1.8, -0.6, 0.8, 2.0],
           "left": [-0.6, -0.8, -0.8, 1.8, 0.6, 0.8, -2.0]}
CENTERING_GAIN = 2.0  # 1/s
#: The rig's reachability monitor updates every this many diff-IK periods: a task only logs its
#: flags (decisions: "The task rig's monitor at a lower rate").
MONITOR_PERIODS = 5


@dataclass
class TaskLog:
    """Sampled at ``rate_hz``: the active arm's ``endpoint`` motion, its angles ``q`` (T, 7), the
    cubes' motions by name, the contact pairs seen and the run's wall time."""

    endpoint: PoseTrajectory
    q: np.ndarray
    cubes: dict[str, PoseTrajectory]
    contacts: set = field(default_factory=set)
    wall_seconds: float = 0.0
    #: ``(T, 2)`` rows ``(t, smallest signed distance robot - obstacles)`` [s, m]; None without obstacles.
    clearance: np.ndarray | None = None
    #: Label pairs (robot body, obstacle) seen at distance <= 0 by the clearance monitor.
    obstacle_touching: set = field(default_factory=set)

    @property
    def t(self) -> np.ndarray:
        """``(T,)`` sample times [s]."""
        return self.endpoint.t


def task_scenario(scenario, side: str):
    """``scenario`` with the rig's null-space posture for ``side`` unless it sets one.

    Not re-validated: :data:`POSTURE` is inside the joint limits (``tests/tasks/test_active_arm.py``).
    """
    control = scenario.control
    if getattr(control, f"{side}_posture") is not None:
        return scenario
    gain = CENTERING_GAIN if control.joint_centering_gain == 0.0 else control.joint_centering_gain
    control = dc.replace(control, joint_centering_gain=gain, **{f"{side}_posture": list(POSTURE[side])})
    return dc.replace(scenario, control=control)


@dataclass
class Rig:
    diagram: object
    station: object
    side: str
    scenario: object
    meshcat: object = None
    logger: object = None
    clearance: object = None
    coupling: object = None

    @property
    def plant(self):
        return self.station.plant

    @property
    def baxter(self):
        return self.station.baxter

    def arm_q(self, q_arm=None) -> np.ndarray:
        """Baxter's full q with arm ``side`` at ``q_arm`` (default: initial)."""
        q = self.station.q0.copy()
        if q_arm is not None:
            q[self.station.controller_baxter.arm_position_indices(self.side)] = q_arm
        return q

    def initial_arm(self) -> np.ndarray:
        return self.station.q0[self.station.controller_baxter.arm_position_indices(self.side)]

    def endpoint_pose(self, q_arm=None) -> RigidTransform:
        return self.station.initial_endpoint_pose(self.side, self.arm_q(q_arm))

    def solve_ik(self, X_WE: RigidTransform, q_seed=None, guesses=()) -> np.ndarray:
        """Arm angles placing the endpoint at ``X_WE`` (station IK, within joint limits), nearest
        ``q_seed``; ``guesses`` are further initial arm angles tried if the seed's solve fails."""
        return solve_arm_ik(self.station, self.side, X_WE, q_seed=self.arm_q(q_seed), guesses=guesses)

    def run(self, duration: float, q_arm0=None, record=None, events=()) -> TaskLog:
        """Simulate ``duration`` seconds from the arm angles ``q_arm0`` (default: the scenario's).

        The samples are the station logger's (the rig's ``rate_hz``, first at t = 0, last at
        ``duration``); contacts are the pairs seen at every 5th sample.  ``events`` are
        ``(t, fn)`` pairs: the simulation pauses at ``t`` and ``fn(root_context)`` changes the
        state (someone moves a cube).
        """
        sim = make_simulator(self.diagram, self.scenario)
        ctx = sim.get_mutable_context()
        self.station.set_initial_conditions(ctx, arm_q=None if q_arm0 is None else {self.side: q_arm0})
        self.logger.clear()
        if self.clearance is not None:
            self.clearance.clear()
        sim.Initialize()
        wall = time.perf_counter()
        if record is not None:
            record.StartRecording()
        for t, change in sorted(events, key=lambda e: e[0]):
            if t < duration:
                sim.AdvanceTo(t)
                change(ctx)
        sim.AdvanceTo(duration)
        wall = time.perf_counter() - wall
        if record is not None:
            record.StopRecording()
            record.PublishRecording()
        slog = self.logger.log()
        out = TaskLog(slog.endpoints[self.side], slog.arm_q(self.side), slog.cubes, slog.contacts, wall)
        if self.clearance is not None:
            out.clearance = np.array(self.clearance.samples, dtype=float).reshape(-1, 2)
            out.obstacle_touching = set(self.clearance.touching)
        return out


@dataclass(frozen=True)
class Avoidance:
    """What the obstacle coupling avoids: ``schedule`` ``[(t_end, names of the cubes moved until
    t_end), ...]`` (the other cubes and the scenario's obstacles are avoided) and ``gains``
    ``{"obstacles": {...}, "cubes": {...}}``, keyword gains of
    :func:`~drake_dmp.dmp.coupling.signed_distance_coupling` per kind of geometry (``"cubes"``
    missing or None: the cubes are not avoided)."""

    schedule: list
    gains: dict = field(default_factory=dict)


def build_rig(scenario, side: str, command_system=None, *, gripper=None, shove=None, meshcat=None,
              coupling: bool = False, rate_hz: float | None = None, video=None, goal=None,
              avoid: Avoidance | None = None) -> Rig:
    """The station with arm ``side`` tracking ``command_system``'s pose output.

    ``gripper`` is ``(times, widths)`` or ``None`` (held closed, for pushing); ``shove`` is
    ``(body_name, force_W, t0, t1)``; ``coupling`` feeds the tracking error to ``dmp.coupling``.
    Without a command system the arm holds its initial pose (for FK/IK queries).  The logger
    samples at ``rate_hz`` (default: the scenario's ``logging.rate_hz``).  ``video`` (e.g. a
    :class:`drake_dmp.reports.video.VideoWriter`: its ``camera`` and ``add(rgb)``) adds a camera
    rendering the run (:func:`drake_dmp.station.video_camera.add_video_camera`).  ``goal`` is
    ``wire(builder, station) -> OutputPort``: the goal that feeds the command's ``dmp.goal``.
    With ``avoid`` (an :class:`Avoidance`) an :class:`~drake_dmp.station.obstacles.ObstacleCoupling`
    keeps the tool clear of the scenario's obstacles and the other cubes through the command's
    ``dmp.coupling_acceleration`` input; a scene with obstacles always gets a clearance monitor.
    """
    scenario = task_scenario(scenario, side)
    builder = DiagramBuilder()
    st = add_station(builder, scenario, meshcat, MONITOR_PERIODS * scenario.control.diff_ik_period)
    frame_station(meshcat, st, side)
    coupler = None
    if command_system is not None:
        cmd = builder.AddSystem(command_system)
        builder.Connect(cmd.GetOutputPort(_pose_port_name(cmd)), st.input_port(f"baxter.{side}.X_WE_desired"))
        if coupling and cmd.HasInputPort("dmp.coupling"):
            err = builder.AddSystem(TrackingError())
            builder.Connect(st.output_port(f"baxter.{side}.X_WE"), err.measured_port)
            builder.Connect(cmd.GetOutputPort("dmp.pose"), err.desired_port)
            builder.Connect(err.get_output_port(0), cmd.GetInputPort("dmp.coupling"))
        if goal is not None:
            builder.Connect(goal(builder, st), cmd.GetInputPort("dmp.goal"))
        coupler = _add_obstacle_coupling(builder, st, side, cmd, avoid) if avoid else None
    grip = builder.AddSystem(GripperSchedule(*gripper) if gripper else GripperSchedule([0.0], [st.gripper_closed(side)]))
    builder.Connect(grip.get_output_port(0), st.input_port(f"baxter.{side}.gripper_width"))
    if shove is not None:
        body, f, t0, t1 = shove
        s = builder.AddSystem(Shove(st.plant.GetBodyByName(body, st.baxter.model_instance), f, t0, t1))
        builder.Connect(s.get_output_port(0), st.plant.get_applied_spatial_force_input_port())
    logger = add_station_logger(builder, st, rate_hz=rate_hz, contacts_every=5)
    clearance = add_clearance_monitor(builder, st, None if rate_hz is None else 1.0 / rate_hz)
    if video is not None:
        add_video_camera(builder, st, video.camera, video.add, side)
    return Rig(builder.Build(), st, side, scenario, meshcat, logger, clearance, coupler)


def _add_obstacle_coupling(builder, st, side: str, cmd, avoid: Avoidance):
    """The obstacle coupling of arm ``side``'s tool into ``cmd`` (None if ``cmd`` takes none)."""
    if not (cmd.HasInputPort("dmp.coupling_acceleration") and cmd.HasOutputPort("dmp.velocity")):
        log.warning("%s has no dmp.coupling_acceleration input: running without obstacle coupling", cmd.get_name())
        return None
    scene = st.scene
    gains = avoid.gains
    fixed = (list(scene.obstacle_geometries.values()), gains.get("obstacles", {}))
    groups = [(t_end, [fixed] + ([] if gains.get("cubes") is None else [
        ([g for name, boxes in scene.cube_boxes.items() if name not in moved for g in boxes], gains["cubes"])]))
        for t_end, moved in avoid.schedule]
    tools = body_geometries(st.plant, tool_bodies(side), st.baxter.model_instance)
    coupler = builder.AddSystem(ObstacleCoupling(tools, groups, st.scenario.control.diff_ik_period))
    builder.Connect(st.output_port("query_object"), coupler.GetInputPort("query_object"))
    builder.Connect(cmd.GetOutputPort("dmp.velocity"), coupler.GetInputPort("dmp.velocity"))
    builder.Connect(coupler.get_output_port(), cmd.GetInputPort("dmp.coupling_acceleration"))
    return coupler


def _pose_port_name(system) -> str:
    for name in ("X_WE", "dmp.pose", "pose"):
        if system.HasOutputPort(name):
            return name
    return system.get_output_port(0).get_name()
