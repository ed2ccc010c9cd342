"""Teleoperation recorder (issue 4, item 1a): a person drives Baxter's endpoint in Meshcat.

The thesis recorded its demonstrations by driving the simulated Baxter's endpoint with a joystick
and extracting the executed endpoint poses from the simulator at its 50 ms step (3.2).  Here::

    Meshcat sliders / keys / gamepad ─▶ MeshcatPoseSliders (Drake) ─▶ baxter.<side>.X_WE_desired
    gripper slider / toggle key ──────▶ GripperSlider ──────────────▶ baxter.<side>.gripper_width
    station (diff IK, contact) ─▶ baxter.<side>.X_WE ─▶ sampled every 50 ms ─▶ Demonstration

Controls (all in the Meshcat page's control panel; keys work while the 3-D view has the focus):

* sliders ``<side> x, y, z`` (world metres, +-``position_range`` around the start) and
  ``<side> roll, pitch, yaw`` (rad, the RollPitchYaw of ``R_WE``); ``<side> gripper width [m]``;
* keys, one slider step per press (held keys repeat): W/S +-x, A/D +-y, E/Q +-z, L/J roll,
  I/K pitch, O/U yaw, X/Z open/close the gripper a step; G toggles open/closed; Escape stops;
* a gamepad (when the browser reports one; otherwise nothing happens): left stick = x/y velocity,
  right stick = z velocity (vertical) and yaw rate (horizontal), button 0 toggles the gripper,
  button 9 (start) stops.  Speeds are ``gamepad_speed`` / ``gamepad_angular_speed`` at full tilt.

The sliders are read between the 50 ms samples, so every consumer of the target inside one step
sees the same value (the ZeroOrderHold advice of ``MeshcatPoseSliders`` holds by construction).

    rec = TeleopRecorder("one_cube")            # prints nothing; the URL is rec.meshcat.web_url()
    result = rec.record()                      # until "Stop recording" (Escape) is pressed
    result.save("teleop.csv")                  # or .npz; drake_dmp.fit(result.demo) learns it
"""

from __future__ import annotations

import dataclasses as dc
import logging
import time

import numpy as np
from pydrake.geometry import Rgba, Sphere
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.visualization import MeshcatPoseSliders

from ..errors import ParameterError, field_error
from ..station.builder import add_station
from ..station.scenario import Scenario, load_scenario
from .operator import THESIS_STEP

log = logging.getLogger(__name__)

#: Slider order of MeshcatPoseSliders and the (decrement, increment) key of each slider.
POSE_AXES = ("roll", "pitch", "yaw", "x", "y", "z")
POSE_KEYS = {"roll": ("KeyJ", "KeyL"), "pitch": ("KeyK", "KeyI"), "yaw": ("KeyU", "KeyO"),
             "x": ("KeyS", "KeyW"), "y": ("KeyD", "KeyA"), "z": ("KeyQ", "KeyE")}
GRIPPER_KEYS = ("KeyZ", "KeyX")
TOGGLE_KEY, STOP_KEY = "KeyG", "Escape"
#: Standard-mapping gamepad: (axis index, sign) per slider coordinate; stick up/left reads negative.
GAMEPAD_AXES = {"x": (1, -1.0), "y": (0, -1.0), "z": (3, -1.0), "yaw": (2, -1.0)}
GAMEPAD_TOGGLE, GAMEPAD_STOP = 0, 9


@dc.dataclass
class TeleopConfig:
    """Controls and pacing of :class:`TeleopRecorder`."""

    side: str = "left"
    sample_period: float = THESIS_STEP      # s, the thesis's step (3.2)
    position_range: float = 0.4             # m, slider half-range around the initial endpoint
    angle_range: float = np.pi              # rad, slider half-range around the initial RPY
    position_step: float = 0.002            # m per key press (and slider resolution)
    angle_step: float = 0.01                # rad per key press
    gripper_step: float = 0.002             # m per key press
    gamepad_speed: float = 0.10             # m/s at full stick
    gamepad_angular_speed: float = 0.5      # rad/s at full stick
    gamepad_deadzone: float = 0.15
    target_realtime_rate: float = 1.0       # 0 = as fast as possible (tests)
    log_period: float = 1.0                 # s of simulated time between progress lines

    def validate(self, scenario: Scenario) -> None:
        if self.side not in scenario.baxter.active_arms:
            raise field_error(ParameterError, "side", self.side,
                              f"must be an active arm of the scenario {list(scenario.baxter.active_arms)}")
        for name in ("sample_period", "position_range", "angle_range", "position_step", "angle_step",
                     "gripper_step", "gamepad_speed", "gamepad_angular_speed", "log_period"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0.0:
                raise field_error(ParameterError, name, value, "must be a positive number")
        if not 0.0 <= self.gamepad_deadzone < 1.0:
            raise field_error(ParameterError, "gamepad_deadzone", self.gamepad_deadzone, "must be in [0, 1)")
        if not np.isfinite(self.target_realtime_rate) or self.target_realtime_rate < 0.0:
            raise field_error(ParameterError, "target_realtime_rate", self.target_realtime_rate, "must be >= 0")
        ratio = self.sample_period / scenario.plant.time_step
        if abs(ratio - round(ratio)) > 1e-6:
            raise field_error(ParameterError, "sample_period", self.sample_period,
                              f"must be a multiple of plant.time_step={scenario.plant.time_step}")


class GripperSlider(LeafSystem):
    """Outputs the value of one Meshcat slider as the 1-vector ``gripper_width`` (metres)."""

    def __init__(self, meshcat, name: str):
        super().__init__()
        self._meshcat, self._name = meshcat, name
        self.DeclareVectorOutputPort("gripper_width", 1, self._calc, {self.time_ticket()})

    def _calc(self, context, output):
        output.SetAtIndex(0, self._meshcat.GetSliderValue(self._name))


@dc.dataclass
class TeleopRecording:
    """What one :meth:`TeleopRecorder.record` produced, all sampled at the same times ``demo.t``."""

    demo: object                 # Demonstration of the executed endpoint pose X_WE
    targets: np.ndarray          # (T, 4, 4) commanded X_WE (the sliders)
    gripper: np.ndarray          # (T,) commanded jaw gap [m]
    ik_status: np.ndarray        # (T, 3) [unreachable, position error m, angle error rad]
    stopped_by: str              # "button", "gamepad", "duration" or "interrupt"
    wall_seconds: float

    def tracking_error(self) -> tuple[np.ndarray, np.ndarray]:
        """Per sample: position error [m] and angle error [rad] of the executed pose vs the target."""
        p_err = np.linalg.norm(self.demo.positions - self.targets[:, :3, 3], axis=1)
        R_rel = np.einsum("tji,tjk->tik", self.targets[:, :3, :3], self.demo.orientations)
        cos = np.clip((np.trace(R_rel, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
        return p_err, np.arccos(cos)

    def save(self, path):
        """Write the demonstration (``.csv`` or ``.npz``); returns the path."""
        from ..demonstrations.io import save_demonstration

        return save_demonstration(self.demo, path)


class TeleopRecorder:
    """The station with Meshcat pose sliders, keys and gamepad on one arm, recording what it executes.

    ``scenario``: a :class:`Scenario` or scenario name; ``meshcat``: an existing Meshcat (default:
    a new headless one); ``arm_q``/``cube_poses``: initial conditions as in
    :meth:`Station.set_initial_conditions`.
    """

    def __init__(self, scenario: Scenario | str | None = "one_cube", config: TeleopConfig | None = None,
                 meshcat=None, arm_q=None, cube_poses=None):
        self.scenario = load_scenario(scenario)
        self.config = config or TeleopConfig()
        self.config.validate(self.scenario)
        if meshcat is None:
            from ..station.visualization import start_meshcat

            meshcat = start_meshcat()
        self.meshcat = meshcat
        side, c = self.config.side, self.config
        builder = DiagramBuilder()
        self.station = add_station(builder, self.scenario, meshcat)
        q0 = None
        if arm_q:
            from ..station import controllers as ctl

            arms = ctl.initial_arm_positions(self.scenario, self.station.controller_baxter)
            arms.update({k: np.asarray(v, dtype=float) for k, v in arm_q.items()})
            q0 = ctl.full_positions(self.station.controller_baxter, arms,
                                    {s: ctl.initial_gripper_width(self.scenario, self.station.controller_baxter, s)
                                     for s in arms})
        X0 = self.station.initial_endpoint_pose(side, q0)
        centre = np.r_[RollPitchYaw(X0.rotation()).vector(), X0.translation()]
        half = np.r_[[c.angle_range] * 3, [c.position_range] * 3]
        self.slider_names = {a: f"{side} {a}" for a in POSE_AXES}
        self.sliders = builder.AddNamedSystem(f"teleop.{side}.pose_sliders", MeshcatPoseSliders(
            meshcat, X0, centre - half, centre + half, np.r_[[c.angle_step] * 3, [c.position_step] * 3],
            [POSE_KEYS[a][0] for a in POSE_AXES], [POSE_KEYS[a][1] for a in POSE_AXES], prefix=side))
        self.slider_names = {a: f"{side}_{a}" for a in POSE_AXES}
        builder.Connect(self.sliders.get_output_port(), self.station.input_port(f"baxter.{side}.X_WE_desired"))

        self.gap_range = self.station.controller_baxter.jaw_gap_range(side)
        self.gripper_slider = f"{side} gripper width [m]"
        meshcat.AddSlider(self.gripper_slider, *self.gap_range, c.gripper_step, self.gap_range[1], *GRIPPER_KEYS)
        gripper = builder.AddNamedSystem(f"teleop.{side}.gripper_slider", GripperSlider(meshcat, self.gripper_slider))
        builder.Connect(gripper.get_output_port(), self.station.input_port(f"baxter.{side}.gripper_width"))
        self.toggle_button, self.stop_button = f"{side} toggle gripper", "Stop recording"
        meshcat.AddButton(self.toggle_button, TOGGLE_KEY)
        meshcat.AddButton(self.stop_button, STOP_KEY)
        meshcat.SetObject("teleop/target", Sphere(0.012), Rgba(1.0, 0.8, 0.1, 0.6))

        self.diagram = builder.Build()
        self.diagram.set_name(f"teleop.{side}")
        self.simulator = Simulator(self.diagram)
        self.station.set_initial_conditions(self.simulator.get_mutable_context(), arm_q=arm_q, cube_poses=cube_poses)
        self.simulator.Initialize()
        self._toggles_seen = 0
        self._residual = dict.fromkeys(POSE_AXES, 0.0)
        self._pad_buttons = np.zeros(0)
        log.info("teleop on %s arm: open %s", side, meshcat.web_url())

    # --- reading and commanding -------------------------------------------------------------------
    def _eval(self, port_name: str):
        return self.station.output_port(port_name).Eval(
            self.station.systems["baxter.command"].GetMyContextFromRoot(self.context) if False else
            self.diagram.GetSubsystemContext(self._owner(port_name), self.context))

    def _owner(self, port_name: str):
        return self.station.output_port(port_name).get_system()

    @property
    def context(self):
        return self.simulator.get_mutable_context()

    def target(self) -> RigidTransform:
        """The commanded endpoint pose (the sliders' pose now)."""
        return RigidTransform(self.sliders.get_output_port().Eval(self.sliders.GetMyContextFromRoot(self.context)))

    def endpoint(self) -> RigidTransform:
        """The executed (measured) endpoint pose ``X_WE`` now."""
        return RigidTransform(self._eval(f"baxter.{self.config.side}.X_WE"))

    def gripper_width(self) -> float:
        return float(self.meshcat.GetSliderValue(self.gripper_slider))

    def set_target(self, X_WE: RigidTransform) -> None:
        """Move the sliders to ``X_WE`` (rounded to the slider steps), as a person dragging them would."""
        self.sliders.SetPose(RigidTransform(X_WE))

    def toggle_gripper(self) -> None:
        """Fully open a closing/closed gripper, fully close an open one."""
        lo, hi = self.gap_range
        self.meshcat.SetSliderValue(self.gripper_slider, lo if self.gripper_width() > 0.5 * (lo + hi) else hi)
