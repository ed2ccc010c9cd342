"""A task's simulation: the Baxter station (``station.builder.add_station``) with one arm driven.

:func:`build_rig` adds the station to a builder and wires a pose source (the operator's signal,
a numpy rollout or a DMP Diagram's ``dmp.pose``) into ``baxter.<side>.X_WE_desired``, a gripper
schedule into ``baxter.<side>.gripper_width``, optionally the phase-stopping coupling and an
external shove; :meth:`Rig.run` simulates and samples a :class:`RunLog` (endpoint pose, arm
angles, cube poses, contacts) at a fixed rate.

The tasks reach across the front of the table; with the station's default null-space posture
(the initial angles) the right elbow swings into the torso there (measured: torso/screen contact
for endpoint targets at y >= -0.1 m).  Unless the scenario sets its own, the rig therefore uses
:data:`POSTURE` (elbow raised and out) with a joint-centering gain.
"""

from __future__ import annotations

import copy
import logging
import time
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from ..station.builder import add_station
from ..station.ik import solve_arm_ik
from .control import GripperSchedule, Shove, TrackingError

log = logging.getLogger(__name__)

#: Null-space posture of diff IK per arm (found by checking IK solutions over the table for
#: collisions with torso and screen).
POSTURE = {"right": [0.6, -0.8, 0.8, 1.8, -0.6, 0.8, 2.0],
           "left": [-0.6, -0.8, -0.8, 1.8, 0.6, 0.8, -2.0]}
CENTERING_GAIN = 2.0  # 1/s


@dataclass
class RunLog:
    """Sampled at ``rate_hz``: ``t`` (T,), ``X_WE`` (T, 4, 4), ``q`` (T, 7), cube poses (T, 4, 4) by name."""

    t: np.ndarray
    X_WE: np.ndarray
    q: np.ndarray
    cubes: dict[str, np.ndarray]
    contacts: set = field(default_factory=set)
    wall_seconds: float = 0.0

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


def task_scenario(scenario, side: str):
    """``scenario`` with the rig's null-space posture for ``side`` unless it sets one."""
    s = copy.deepcopy(scenario)
    if getattr(s.control, f"{side}_posture") is None:
        setattr(s.control, f"{side}_posture", list(POSTURE[side]))
        if s.control.joint_centering_gain == 0.0:
            s.control.joint_centering_gain = CENTERING_GAIN
    return s


@dataclass
class Rig:
    diagram: object
    station: object
    side: str
    scenario: object
    meshcat: object = None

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

    def solve_ik(self, X_WE: RigidTransform, q_seed=None) -> np.ndarray:
        """Arm angles placing the endpoint at ``X_WE`` (station IK, within joint limits)."""
        return solve_arm_ik(self.station, self.side, X_WE, q_seed=self.arm_q(q_seed))

    def run(self, duration: float, q_arm0=None, rate_hz: float = 50.0, record=None) -> RunLog:
        """Simulate ``duration`` seconds from the arm angles ``q_arm0`` (default: the scenario's)."""
        sim = Simulator(self.diagram)
        ctx = sim.get_mutable_context()
        self.station.set_initial_conditions(ctx, arm_q=None if q_arm0 is None else {self.side: q_arm0})
        sim.Initialize()
        plant, st = self.plant, self.station
        plant_ctx = plant.GetMyContextFromRoot(ctx)
        X_port = st.output_port(f"baxter.{self.side}.X_WE")
        cube_ports = {n: st.output_port(f"cube.{n}.X_WC") for n in st.scene.cube_bodies}
        idx = self.baxter.arm_position_indices(self.side)
        ts, X, qs, cubes, contacts = [], [], [], {n: [] for n in cube_ports}, set()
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
            X.append(_eval(X_port, ctx).GetAsMatrix4())
            qs.append(plant.GetPositions(plant_ctx)[idx])
            for name, port in cube_ports.items():
                cubes[name].append(_eval(port, ctx).GetAsMatrix4())
            if k % 5 == 0:
                inspector = inspector or _eval(st.output_port("query_object"), ctx).inspector()
                contacts |= _contact_pairs(plant, _eval(st.output_port("contact_results"), ctx), inspector)
        wall = time.perf_counter() - wall
        if record is not None:
            record.StopRecording()
            record.PublishRecording()
        return RunLog(np.array(ts), np.array(X), np.array(qs), {k: np.array(v) for k, v in cubes.items()},
                      contacts, wall)


def _eval(port, root_context):
    """Evaluate a (subsystem's) output port in the root context."""
    return port.Eval(port.get_system().GetMyContextFromRoot(root_context))


def _contact_pairs(plant, res, inspector) -> set:
    """Body-name pairs in contact now (point pairs and hydroelastic surfaces); cubes by instance."""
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


def build_rig(scenario, side: str, command_system=None, gripper=None, shove=None, meshcat=None,
              coupling: bool = False) -> Rig:
    """The station with arm ``side`` tracking ``command_system``'s pose output.

    ``gripper`` is ``(times, widths)`` or ``None`` (held closed, for pushing); ``shove`` is
    ``(body_name, force_W, t0, t1)``; ``coupling`` feeds the tracking error to ``dmp.coupling``.
    Without a command system the arm holds its initial pose (for FK/IK queries).
    """
    scenario = task_scenario(scenario, side)
    builder = DiagramBuilder()
    st = add_station(builder, scenario, meshcat)
    if command_system is not None:
        cmd = builder.AddSystem(command_system)
        builder.Connect(cmd.GetOutputPort(_pose_port_name(cmd)), st.input_port(f"baxter.{side}.X_WE_desired"))
        if coupling and cmd.HasInputPort("dmp.coupling"):
            err = builder.AddSystem(TrackingError())
            builder.Connect(st.output_port(f"baxter.{side}.X_WE"), err.measured_port)
            builder.Connect(cmd.GetOutputPort("dmp.pose"), err.desired_port)
            builder.Connect(err.get_output_port(0), cmd.GetInputPort("dmp.coupling"))
    closed = st.baxter.jaw_gap_range(side)[0]
    grip = builder.AddSystem(GripperSchedule(*gripper) if gripper else GripperSchedule([0.0], [closed]))
    builder.Connect(grip.get_output_port(0), st.input_port(f"baxter.{side}.gripper_width"))
    if shove is not None:
        body, f, t0, t1 = shove
        s = builder.AddSystem(Shove(st.plant.GetBodyByName(body, st.baxter.model_instance), f, t0, t1))
        builder.Connect(s.get_output_port(0), st.plant.get_applied_spatial_force_input_port())
    return Rig(builder.Build(), st, side, scenario, meshcat)


def _pose_port_name(system) -> str:
    for name in ("X_WE", "dmp.pose", "pose"):
        if system.HasOutputPort(name):
            return name
    return system.get_output_port(0).get_name()
