"""The Baxter station: plant + scene + controllers in a caller's builder, or as one Diagram.

Ports (dotted names; inputs exist for every *active* arm, ``gripper_width`` for both hands):

=============================== ====== ==============================================================
``baxter.<side>.X_WE_desired``  in     RigidTransform (abstract): desired endpoint pose in world;
                                       unconnected = hold the initial endpoint pose
``baxter.<side>.gripper_width`` in     [m] inner jaw gap (1-vector); unconnected = initial width
``baxter.state``                out    Baxter's [q; v] (19 + 19: head, arms, fingers; plant order)
``baxter.<side>.X_WE``          out    measured endpoint (``<side>_gripper`` frame) pose
``baxter.<side>.q_command``     out    full q commanded by that arm's diff IK (active arms)
``baxter.<side>.ik_status``     out    [unreachable 0/1, command position error m, angle error rad,
                                       measured position error m, angle error rad, blocked 0/1,
                                       diff IK status 0/1/2, joint speed / limit] (``monitor.py``)
``cube.<name>.X_WC``            out    pose of each cube
``body_poses``                  out    every body's pose (plant output)
``contact_results``             out    the plant's ContactResults
``query_object``                out    SceneGraph's QueryObject
=============================== ====== ==============================================================

Wiring a pose source (e.g. a DMP diagram) into the station::

    builder = DiagramBuilder()
    station = add_station(builder, "one_cube")                 # Scenario, shipped name or YAML path
    dmp = builder.AddSystem(my_pose_source)                    # outputs an AbstractValue RigidTransform
    builder.Connect(dmp.GetOutputPort("dmp.pose"), station.input_port("baxter.left.X_WE_desired"))
    logger = add_station_logger(builder, station)              # drake_dmp.station.logs
    diagram = builder.Build()
    simulator = Simulator(diagram)
    station.set_initial_conditions(simulator.get_mutable_context(), arm_q={"left": q_start})
    simulator.AdvanceTo(5.0)
    # Eval() of an abstract output returns a live reference: copy it (RigidTransform(X)) to keep it.
"""

from __future__ import annotations

import dataclasses as dc
import logging
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, StateInterpolatorWithDiscreteDerivative

from ..errors import ParameterError, field_error
from ..systems.collectable import LeafSystem
from . import controllers as ctl
from . import facts, scene
from .baxter import BaxterInstance, add_baxter
from .facts import SIDES
from .monitor import ReachabilityMonitor
from .scenario import Scenario, as_scenario
from .visualization import add_meshcat, start_meshcat

log = logging.getLogger(__name__)


class BodyPoseSelector(LeafSystem):
    """Picks one body's pose out of the plant's ``body_poses`` output."""

    def __init__(self, body_index: int):
        super().__init__()
        self._index = int(body_index)
        self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
        self.DeclareAbstractOutputPort("X_WB", lambda: AbstractValue.Make(RigidTransform()), self._calc)

    def _calc(self, context, output):
        output.set_value(self.get_input_port(0).Eval(context)[self._index])


@dc.dataclass
class Station:
    """Handle of a station added to a builder: its systems, named ports and initial conditions."""

    scenario: Scenario
    plant: MultibodyPlant
    scene_graph: object
    baxter: BaxterInstance
    controller_plant: MultibodyPlant
    controller_baxter: BaxterInstance
    scene: scene.SceneHandles
    q0: np.ndarray
    inputs: dict[str, object] = dc.field(default_factory=dict)
    outputs: dict[str, object] = dc.field(default_factory=dict)
    systems: dict[str, object] = dc.field(default_factory=dict)
    meshcat: object = None
    diagram: Diagram | None = None

    @property
    def active_arms(self) -> tuple[str, ...]:
        return tuple(self.scenario.baxter.active_arms)

    def input_port(self, name: str):
        return self.inputs[name]

    def output_port(self, name: str):
        return self.outputs[name]

    # --- gripper ---------------------------------------------------------------------------------
    def gripper_closed(self, side: str) -> float:
        """The ``gripper_width`` command [m] that closes hand ``side`` fully."""
        return self.controller_baxter.jaw_gap_range(side)[0]

    def gripper_open(self, side: str) -> float:
        """The ``gripper_width`` command [m] that opens hand ``side`` fully."""
        return self.controller_baxter.jaw_gap_range(side)[1]

    def _checked_width(self, side: str, width) -> float:
        if side not in SIDES:
            raise field_error(ParameterError, "gripper_widths", side, f"keys must be in {SIDES}")
        closed, opened = self.controller_baxter.jaw_gap_range(side)
        w = float(width)
        if not (np.isfinite(w) and closed - 1e-9 <= w <= opened + 1e-9):
            raise field_error(ParameterError, f"gripper_widths[{side!r}]", width,
                              f"must be in [{closed:.4f}, {opened:.4f}] m (the {side} jaw range)")
        return w

    # --- initial conditions -----------------------------------------------------------------------
    def initial_endpoint_pose(self, side: str, q: np.ndarray | None = None) -> RigidTransform:
        """FK of the endpoint for Baxter positions ``q`` (default: the initial ones)."""
        context = self.controller_plant.CreateDefaultContext()
        self.controller_plant.SetPositions(context, self.q0 if q is None else q)
        return self.controller_baxter.gripper_frame(side).CalcPoseInWorld(context)

    def set_initial_conditions(self, root_context, arm_q: dict[str, np.ndarray] | None = None,
                               gripper_widths: dict[str, float] | None = None,
                               cube_poses: dict[str, RigidTransform] | None = None) -> np.ndarray:
        """Set Baxter's joints, the cubes and the controllers' states consistently in ``root_context``.

        Missing entries keep the scenario's values.  Returns Baxter's full initial q.  Arm angles
        outside the model's joint limits and widths outside the hand's jaw range are a
        :class:`~drake_dmp.errors.ParameterError` naming the joint (diff IK cannot start outside its
        limits: it finds no solution and the arm freezes).
        """
        arms = ctl.initial_arm_positions(self.scenario, self.controller_baxter)
        arms.update({side: _checked_arm_q(side, q) for side, q in (arm_q or {}).items()})
        widths = {s: ctl.initial_gripper_width(self.scenario, self.controller_baxter, s) for s in SIDES}
        widths.update({side: self._checked_width(side, w) for side, w in (gripper_widths or {}).items()})
        q0 = ctl.full_positions(self.controller_baxter, arms, widths)
        plant_context = self.plant.GetMyMutableContextFromRoot(root_context)
        self.plant.SetPositions(plant_context, self.baxter.model_instance, q0)
        self.plant.SetVelocities(plant_context, self.baxter.model_instance, np.zeros(len(q0)))
        scene.set_cube_poses(self.plant, plant_context, self.scenario, self.scene, cube_poses)
        command = self.systems["baxter.command"]
        command.set_defaults(command.GetMyMutableContextFromRoot(root_context), q0, widths)
        interp = self.systems["baxter.desired_state"]
        interp.set_initial_position(interp.GetMyMutableContextFromRoot(root_context), q0)
        for side in self.active_arms:
            ik = self.systems[f"baxter.{side}.diff_ik"]
            ik.SetPositions(ik.GetMyMutableContextFromRoot(root_context), q0)
            hold = self.systems[f"baxter.{side}.pose_hold"]
            hold.set_default_pose(hold.GetMyMutableContextFromRoot(root_context), self.initial_endpoint_pose(side, q0))
        return q0


def add_station(builder: DiagramBuilder, scenario: Scenario | str | Path | None = None, meshcat=None,
                monitor_period: float | None = None) -> Station:
    """Add the plant (Baxter, table, cubes), SceneGraph and Baxter's controllers to ``builder``.

    Parameters
    ----------
    builder
        The DiagramBuilder to add to.
    scenario
        A :class:`Scenario` (used as given: :func:`load_scenario` validated it), or a shipped
        scenario name or YAML path, loaded here; ``None`` is ``"default"``.
    meshcat
        A Meshcat to visualize in; ``None`` creates one only when
        ``scenario.visualization.enable_meshcat_creation`` is set.
    monitor_period
        Seconds between the reachability monitor's updates (``monitor.py``); default: the
        diff-IK period.

    Returns
    -------
    Station
        The handle: systems, named ports (see this module's table) and initial conditions.
    """
    scenario = as_scenario(scenario)
    if meshcat is None and scenario.visualization.enable_meshcat_creation:
        meshcat = start_meshcat()
    plant, scene_graph, baxter, handles = add_station_plant(builder, scenario)

    ctrl_plant, ctrl_baxter = ctl.make_controller_plant(scenario)
    arms = ctl.initial_arm_positions(scenario, ctrl_baxter)
    widths = {s: ctl.initial_gripper_width(scenario, ctrl_baxter, s) for s in SIDES}
    q0 = ctl.full_positions(ctrl_baxter, arms, widths)
    _set_default_positions(plant, baxter, q0)
    _set_default_positions(ctrl_plant, ctrl_baxter, q0)

    st = Station(scenario, plant, scene_graph, baxter, ctrl_plant, ctrl_baxter, handles, q0, meshcat=meshcat)
    add = builder.AddNamedSystem

    command = add("baxter.command", ctl.BaxterCommand(ctrl_baxter, scenario.baxter.active_arms, q0, widths))
    interp = add("baxter.desired_state",
                 StateInterpolatorWithDiscreteDerivative(len(q0), scenario.control.diff_ik_period, True))
    selector = add("baxter.actuated_state", MatrixGain(ctl.desired_state_selector(plant, baxter, ctrl_plant)))
    builder.Connect(command.get_output_port(), interp.get_input_port())
    builder.Connect(interp.get_output_port(), selector.get_input_port())
    builder.Connect(selector.get_output_port(), plant.get_desired_state_input_port(baxter.model_instance))
    st.systems.update({"baxter.command": command, "baxter.desired_state": interp})

    endpoints = add("baxter.endpoints", ctl.EndpointPoses(ctrl_plant, ctrl_baxter))
    builder.Connect(plant.get_state_output_port(baxter.model_instance), endpoints.get_input_port())
    st.outputs["baxter.state"] = plant.get_state_output_port(baxter.model_instance)
    for side in SIDES:
        st.outputs[f"baxter.{side}.X_WE"] = endpoints.GetOutputPort(f"{side}.X_WE")
        st.inputs[f"baxter.{side}.gripper_width"] = command.width_input(side)

    for side in scenario.baxter.active_arms:
        _add_arm(builder, st, side, command, endpoints, monitor_period)

    for cube in scenario.cubes:
        pick = add(f"cube.{cube.name}.pose", BodyPoseSelector(handles.cube_bodies[cube.name].index()))
        builder.Connect(plant.get_body_poses_output_port(), pick.get_input_port())
        st.outputs[f"cube.{cube.name}.X_WC"] = pick.get_output_port()
    st.outputs["body_poses"] = plant.get_body_poses_output_port()
    st.outputs["contact_results"] = plant.get_contact_results_output_port()
    st.outputs["query_object"] = scene_graph.get_query_output_port()

    if meshcat is not None:
        add_meshcat(builder, st, meshcat)
    log.info("station: %d cubes, active arms %s, contact %s, dt %.4f s", len(scenario.cubes),
             scenario.baxter.active_arms, scenario.plant.contact_model, scenario.plant.time_step)
    return st


def add_station_plant(builder: DiagramBuilder, scenario: Scenario):
    """The finalized plant of the station (Baxter, table, cubes at rest) and its SceneGraph.

    Returns ``(plant, scene_graph, baxter, handles)``; no controllers, no Python systems.
    """
    plant, scene_graph = AddMultibodyPlant(scenario.plant, builder)
    plant.set_name("plant")
    scene_graph.set_name("scene_graph")
    baxter = add_baxter(plant, X_WB=RigidTransform([0, 0, scenario.baxter.base_height]))
    handles = scene.add_scene(plant, scenario)
    ctl.configure_actuators(plant, baxter, scenario.control)
    plant.Finalize()
    scene.filter_scene_collisions(scene_graph, handles, scenario.plant.contact_model)
    scene.configure_finger_pads(plant, scene_graph, baxter, scenario)
    for cube in scenario.cubes:
        plant.SetDefaultFloatingBaseBodyPose(handles.cube_bodies[cube.name], scene.cube_initial_pose(scenario, cube))
    return plant, scene_graph, baxter, handles


def _add_arm(builder: DiagramBuilder, st: Station, side: str, command, endpoints, monitor_period=None) -> None:
    """Pose hold, diff IK and reachability monitor of one active arm, wired and exported."""
    add, plant, baxter, scenario = builder.AddNamedSystem, st.plant, st.baxter, st.scenario
    ctrl_plant, ctrl_baxter, q0 = st.controller_plant, st.controller_baxter, st.q0
    hold = add(f"baxter.{side}.pose_hold", ctl.PoseHold(st.initial_endpoint_pose(side)))
    ik = add(f"baxter.{side}.diff_ik", ctl.make_diff_ik(ctrl_plant, ctrl_baxter, side, scenario, q0))
    monitor = add(f"baxter.{side}.reachability", ReachabilityMonitor(
        ctrl_plant, ctrl_baxter, side, scenario.control,
        ctl.diff_ik_parameters(ctrl_plant, ctrl_baxter, side, scenario.control, q0), monitor_period))
    builder.Connect(hold.get_output_port(), ik.GetInputPort("X_AE_desired"))
    builder.Connect(hold.get_output_port(), monitor.GetInputPort("X_WE_desired"))
    builder.Connect(ik.get_output_port(), monitor.GetInputPort("q_command"))
    builder.Connect(endpoints.GetOutputPort(f"{side}.X_WE"), monitor.GetInputPort("X_WE_measured"))
    builder.Connect(plant.get_state_output_port(baxter.model_instance), monitor.GetInputPort("baxter.state"))
    builder.Connect(ik.get_output_port(), command.q_input(side))
    st.inputs[f"baxter.{side}.X_WE_desired"] = hold.get_input_port()
    st.outputs[f"baxter.{side}.q_command"] = ik.get_output_port()
    st.outputs[f"baxter.{side}.ik_status"] = monitor.GetOutputPort("ik_status")
    st.systems.update({f"baxter.{side}.diff_ik": ik, f"baxter.{side}.pose_hold": hold,
                       f"baxter.{side}.reachability": monitor})


def _checked_arm_q(side: str, q) -> np.ndarray:
    """7 finite arm angles inside the model's joint limits, else a ParameterError naming the joint."""
    if side not in SIDES:
        raise field_error(ParameterError, "arm_q", side, f"keys must be in {SIDES}")
    q = np.asarray(q, dtype=float)
    if q.shape != (7,) or not np.all(np.isfinite(q)):
        raise field_error(ParameterError, f"arm_q[{side!r}]", q.tolist(), "must be 7 finite angles")
    facts.check_arm_limits(side, q, f"arm_q[{side!r}]", ParameterError)
    return q


def _set_default_positions(plant: MultibodyPlant, baxter: BaxterInstance, q: np.ndarray) -> None:
    plant.SetDefaultPositions(baxter.model_instance, q)


def build_station_with_handle(scenario: Scenario | str | Path | None = None,
                              meshcat=None) -> tuple[Diagram, Station]:
    """:func:`build_station` that also returns the :class:`Station` handle."""
    builder = DiagramBuilder()
    st = add_station(builder, scenario, meshcat)
    for name, port in st.inputs.items():
        builder.ExportInput(port, name)
    for name, port in st.outputs.items():
        builder.ExportOutput(port, name)
    diagram = builder.Build()
    diagram.set_name("station")
    st.diagram = diagram
    return diagram, st


def build_station(scenario: Scenario | str | Path | None = None, meshcat=None) -> Diagram:
    """The whole station as one Diagram named ``station`` (``scenario``, ``meshcat``: as for
    :func:`add_station`), every port of the :class:`Station` exported under its dotted name."""
    return build_station_with_handle(scenario, meshcat)[0]


def make_simulator(diagram: Diagram, scenario: Scenario) -> Simulator:
    """A Simulator of ``diagram`` with the scenario's ``simulator`` config (Drake's SimulatorConfig) applied."""
    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    return simulator
