"""Teleoperation recorder: a person drives Baxter's endpoint in Meshcat.

The thesis recorded its demonstrations by driving the simulated Baxter's endpoint with a joystick
and extracting the executed endpoint poses from the simulator at its 50 ms step (3.2).  Here::

    Meshcat sliders / keys / gamepad ─▶ MeshcatPoseSliders (Drake) ─▶ baxter.<side>.X_WE_desired
    gripper slider / toggle key ──────▶ GripperSlider ──────────────▶ baxter.<side>.gripper_width
    station (diff IK, contact) ─▶ baxter.<side>.X_WE ─▶ sampled every 50 ms ─▶ Demonstration

Controls (all in the Meshcat page's control panel; keys work while the 3-D view has the focus):

* sliders ``<side> x, y, z`` (world metres, +-``position_range`` around the start) and
  ``<side> roll, pitch, yaw`` (rad, the RollPitchYaw of ``R_WE``); ``<side> gripper width [m]``;
* keys, one slider step per press (held keys repeat): W/S or Up/Down +-x, A/D or Left/Right +-y,
  E/Q or PageUp/PageDown +-z, L/J roll, I/K pitch, O/U yaw, X/Z open/close the gripper a step;
  G toggles open/closed; Escape stops (the arrow and page keys are buttons, polled every sample);
* a gamepad (when the browser reports one; otherwise nothing happens): left stick = x/y velocity,
  right stick = z velocity (vertical) and yaw rate (horizontal), button 0 toggles the gripper,
  button 9 (start) stops.  Speeds are ``gamepad_speed`` / ``gamepad_angular_speed`` at full tilt.

The sliders are read between the 50 ms samples, so every consumer of the target inside one step
sees the same value (the ZeroOrderHold advice of ``MeshcatPoseSliders`` holds by construction).

The view shows a caption (:func:`teleop_caption`: the scene, the arm, the controls, the recording's
state and, once it ends, what was saved) and the recorded endpoint path, growing as it is recorded
(and in the HTML replay as it was recorded).

    rec = TeleopRecorder("one_cube")            # prints nothing; the URL is rec.meshcat.web_url()
    result = rec.record()                      # until "Stop recording" (Escape) is pressed
    result.save("teleop.csv")                  # or .npz; drake_dmp.fit(result.demo) learns it
"""

from __future__ import annotations

import dataclasses as dc
import logging
import time
from pathlib import Path

import numpy as np
from pydrake.geometry import Rgba, Sphere
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.visualization import MeshcatPoseSliders

from ..demonstrations.io import save_demonstration
from ..demonstrations.types import Demonstration
from ..dmp.rotations import rotation_angle
from ..errors import ParameterError, field_error
from ..station.builder import add_station
from ..station.camera import frame_station
from ..station.controllers import initial_gripper_width
from ..station.monitor import IK_STATUS_FIELDS
from ..station.scenario import Scenario, as_scenario
from ..station.visualization import (
    CAPTION,
    draw_growing_tube,
    save_recording,
    show_caption,
    start_meshcat,
    start_recording,
)
from ..systems.collectable import LeafSystem
from .operator import THESIS_STEP

_UNREACHABLE = IK_STATUS_FIELDS.index("unreachable")

log = logging.getLogger(__name__)

#: Slider order of MeshcatPoseSliders and the (decrement, increment) key of each slider.
POSE_AXES = ("roll", "pitch", "yaw", "x", "y", "z")
POSE_KEYS = {"roll": ("KeyJ", "KeyL"), "pitch": ("KeyK", "KeyI"), "yaw": ("KeyU", "KeyO"),
             "x": ("KeyS", "KeyW"), "y": ("KeyD", "KeyA"), "z": ("KeyQ", "KeyE")}
#: Second key set for translation: buttons (keycode -> slider, direction), polled every sample.
NUDGE_KEYS = {"ArrowUp": ("x", 1.0), "ArrowDown": ("x", -1.0), "ArrowLeft": ("y", 1.0),
              "ArrowRight": ("y", -1.0), "PageUp": ("z", 1.0), "PageDown": ("z", -1.0)}
GRIPPER_KEYS = ("KeyZ", "KeyX")
TOGGLE_KEY, STOP_KEY = "KeyG", "Escape"
#: Standard-mapping gamepad: (axis index, sign) per slider coordinate; stick up/left reads negative.
GAMEPAD_AXES = {"x": (1, -1.0), "y": (0, -1.0), "z": (3, -1.0), "yaw": (2, -1.0)}
GAMEPAD_TOGGLE, GAMEPAD_STOP = 0, 9
#: The recorded path: drawn as the demonstrations are in the task views (dark grey), redrawn
#: every ``PATH_REDRAW`` s of recording (only its last piece is sent again).
PATH, PATH_RGBA, PATH_REDRAW = "teleop/path", (0.15, 0.15, 0.15, 1.0), 0.25


def teleop_caption(scene: str, side: str, state: str) -> tuple[str, list[str]]:
    """``(title, lines)`` of the teleop view: the ``scene`` and arm, what the controls do, ``state``
    (e.g. ``"recording ..."``, or what a finished recording saved)."""
    return f"teleop: {side} arm, {scene}", [
        "sliders / keys: x W/S, y A/D, z E/Q (or arrows, PgUp/PgDn)",
        "roll L/J, pitch I/K, yaw O/U; gripper X/Z, G toggles",
        "Escape or 'Stop recording' ends the recording",
        state]


@dc.dataclass
class TeleopConfig:
    """Controls and pacing of :class:`TeleopRecorder`."""

    side: str = "left"
    sample_period: float = THESIS_STEP      # s, the thesis's step (3.2)
    position_range: float = 0.4             # m, slider half-range around the initial endpoint
    angle_range: float = np.pi              # rad, slider half-range around the initial RPY
    position_step: float = 0.002            # m per key press (and slider resolution)
    angle_step: float = 0.01                # rad per key press
    gripper_step: float = 0.001             # m per key press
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
    """Outputs one Meshcat slider's value, clipped to ``[lo, hi]``, as the 1-vector ``gripper_width`` [m].

    (The slider rounds to multiples of its step, which may fall just outside the hand's range.)
    """

    def __init__(self, meshcat, name: str, lo: float, hi: float):
        super().__init__()
        self._meshcat, self._name, self._range = meshcat, name, (float(lo), float(hi))
        self.DeclareVectorOutputPort("gripper_width", 1, self._calc, {self.time_ticket()})

    def _calc(self, context, output):
        output.SetAtIndex(0, np.clip(self._meshcat.GetSliderValue(self._name), *self._range))


@dc.dataclass
class TeleopRecording:
    """What one :meth:`TeleopRecorder.record` produced, all sampled at the same times ``demo.t``."""

    demo: object                 # Demonstration of the executed endpoint pose X_WE
    targets: np.ndarray          # (T, 4, 4) commanded X_WE (the sliders)
    gripper: np.ndarray          # (T,) commanded jaw gap [m]
    ik_status: np.ndarray        # (T, 8) the station monitor's ik_status, columns IK_STATUS_FIELDS
    stopped_by: str              # "button", "gamepad", "duration" or "interrupt"
    wall_seconds: float

    def ik(self, field: str) -> np.ndarray:
        """(T,) one column of :attr:`ik_status` by its name in ``IK_STATUS_FIELDS`` (station/monitor.py)."""
        return self.ik_status[:, IK_STATUS_FIELDS.index(field)]

    def tracking_error(self) -> tuple[np.ndarray, np.ndarray]:
        """Per sample: position error [m] and angle error [rad] of the executed pose vs the target."""
        p_err = np.linalg.norm(self.demo.positions - self.targets[:, :3, 3], axis=1)
        return p_err, rotation_angle(self.targets[:, :3, :3], self.demo.orientations)

    def save(self, path):
        """Write the demonstration (``.csv`` or ``.npz``); returns the path."""
        return save_demonstration(self.demo, path)


class TeleopRecorder:
    """The station with Meshcat pose sliders, keys and gamepad on one arm, recording what it executes.

    ``scenario``: a :class:`Scenario` or scenario name; ``meshcat``: an existing Meshcat (default:
    a new headless one); ``arm_q``/``cube_poses``: initial conditions as in
    :meth:`Station.set_initial_conditions`.
    """

    def __init__(self, scenario: Scenario | str | None = "one_cube", config: TeleopConfig | None = None,
                 meshcat=None, arm_q=None, cube_poses=None):
        self.scenario = as_scenario(scenario)
        cubes = [c.name for c in self.scenario.cubes]
        self.scene = ((f"scene {Path(scenario).stem}" if isinstance(scenario, (str, Path)) else "scene")
                      + (f" ({', '.join(cubes)} cube{'s' if len(cubes) > 1 else ''})" if cubes else ""))
        self.config = config or TeleopConfig()
        self.config.validate(self.scenario)
        if meshcat is None:
            meshcat = start_meshcat()
        self.meshcat = meshcat
        side, c = self.config.side, self.config
        builder = DiagramBuilder()
        self.station = add_station(builder, self.scenario, meshcat)
        frame_station(meshcat, self.station, side)
        X0 = self.station.initial_endpoint_pose(side)  # slider ranges are centred here
        centre = np.r_[RollPitchYaw(X0.rotation()).vector(), X0.translation()]
        half = np.r_[[c.angle_range] * 3, [c.position_range] * 3]
        self.sliders = builder.AddNamedSystem(f"teleop.{side}.pose_sliders", MeshcatPoseSliders(
            meshcat, X0, centre - half, centre + half, np.r_[[c.angle_step] * 3, [c.position_step] * 3],
            [POSE_KEYS[a][0] for a in POSE_AXES], [POSE_KEYS[a][1] for a in POSE_AXES], prefix=side))
        self.slider_names = {a: f"{side}_{a}" for a in POSE_AXES}
        builder.Connect(self.sliders.get_output_port(), self.station.input_port(f"baxter.{side}.X_WE_desired"))
        # At initialisation the sliders take the measured endpoint pose (so ``arm_q`` starts still).
        builder.Connect(self.station.output_port(f"baxter.{side}.X_WE"), self.sliders.get_input_port())

        self.gap_range = self.station.controller_baxter.jaw_gap_range(side)
        self.gripper_slider = f"{side} gripper width [m]"
        width0 = initial_gripper_width(self.scenario, self.station.controller_baxter, side)
        meshcat.AddSlider(self.gripper_slider, *self.gap_range, c.gripper_step, width0, *GRIPPER_KEYS)
        gripper = builder.AddNamedSystem(f"teleop.{side}.gripper_slider",
                                         GripperSlider(meshcat, self.gripper_slider, *self.gap_range))
        builder.Connect(gripper.get_output_port(), self.station.input_port(f"baxter.{side}.gripper_width"))
        self.toggle_button, self.stop_button = f"{side} toggle gripper", "Stop recording"
        meshcat.AddButton(self.toggle_button, TOGGLE_KEY)
        meshcat.AddButton(self.stop_button, STOP_KEY)
        self.nudge_buttons = {f"{side} {'+' if d > 0 else '-'}{axis} ({key})": (axis, d)
                              for key, (axis, d) in NUDGE_KEYS.items()}
        for name, key in zip(self.nudge_buttons, NUDGE_KEYS):
            meshcat.AddButton(name, key)
        self._clicks_seen = dict.fromkeys(self.nudge_buttons, 0)
        meshcat.SetObject("teleop/target", Sphere(0.012), Rgba(1.0, 0.8, 0.1, 0.6))

        self.diagram = builder.Build()
        self.diagram.set_name(f"teleop.{side}")
        self.simulator = Simulator(self.diagram)
        self.station.set_initial_conditions(self.simulator.get_mutable_context(), arm_q=arm_q, cube_poses=cube_poses)
        self.simulator.Initialize()
        self._toggles_seen = 0
        self._residual = dict.fromkeys(POSE_AXES, 0.0)
        self._pad_buttons = np.zeros(0)
        self.show_state("not recording yet")
        log.info("teleop on %s arm: open %s", side, meshcat.web_url())

    def show_state(self, state: str) -> None:
        """Show the caption (:func:`teleop_caption`) with the recording's ``state`` in the view."""
        title, lines = teleop_caption(self.scene, self.config.side, state)
        show_caption(self.meshcat, title, lines, [(PATH_RGBA, "recorded path")])

    # --- reading and commanding -------------------------------------------------------------------
    def _eval(self, port_name: str):
        port = self.station.output_port(port_name)
        return port.Eval(self.diagram.GetSubsystemContext(port.get_system(), self.context))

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
        """The commanded jaw gap [m] (the slider, clipped to the hand's range)."""
        return float(np.clip(self.meshcat.GetSliderValue(self.gripper_slider), *self.gap_range))

    def set_target(self, X_WE: RigidTransform) -> None:
        """Move the sliders to ``X_WE`` (rounded to the slider steps), as a person dragging them would."""
        self.sliders.SetPose(RigidTransform(X_WE))

    def toggle_gripper(self) -> None:
        """Fully open a closing/closed gripper, fully close an open one."""
        lo, hi = self.gap_range
        self.meshcat.SetSliderValue(self.gripper_slider, lo if self.gripper_width() > 0.5 * (lo + hi) else hi)

    # --- polling the person ------------------------------------------------------------------------
    def _nudge(self, axis: str, delta: float) -> None:
        """Move one pose slider by ``delta``, carrying what the slider step rounds away to the next call."""
        name = self.slider_names[axis]
        wanted = self.meshcat.GetSliderValue(name) + self._residual[axis] + delta
        got = self.meshcat.SetSliderValue(name, wanted)
        step = self.config.angle_step if axis in POSE_AXES[:3] else self.config.position_step
        self._residual[axis] = float(np.clip(wanted - got, -step, step))

    def _poll_gamepad(self, dt: float) -> bool:
        """Apply the gamepad's sticks for ``dt`` seconds; True when its stop button was pressed."""
        pad = self.meshcat.GetGamepad()
        if pad.index is None or not pad.axes:
            return False
        c = self.config
        axes = np.asarray(pad.axes, dtype=float)
        for axis, (i, sign) in GAMEPAD_AXES.items():
            if i < axes.size and abs(axes[i]) > c.gamepad_deadzone:
                speed = c.gamepad_angular_speed if axis == "yaw" else c.gamepad_speed
                self._nudge(axis, sign * axes[i] * speed * dt)
        buttons = np.asarray(pad.button_values, dtype=float)
        pressed = buttons > 0.5
        before = np.zeros_like(pressed)
        n = min(self._pad_buttons.size, pressed.size)
        before[:n] = self._pad_buttons[:n] > 0.5
        self._pad_buttons = buttons
        if GAMEPAD_TOGGLE < pressed.size and pressed[GAMEPAD_TOGGLE] and not before[GAMEPAD_TOGGLE]:
            self.toggle_gripper()
        return bool(GAMEPAD_STOP < pressed.size and pressed[GAMEPAD_STOP] and not before[GAMEPAD_STOP])

    def _poll(self, dt: float) -> str | None:
        """Read buttons and gamepad once; the reason to stop, if any."""
        clicks = self.meshcat.GetButtonClicks(self.toggle_button)
        for _ in range(clicks - self._toggles_seen):
            self.toggle_gripper()
        self._toggles_seen = clicks
        for name, (axis, sign) in self.nudge_buttons.items():
            clicks = self.meshcat.GetButtonClicks(name)
            if clicks > self._clicks_seen[name]:
                self._nudge(axis, sign * (clicks - self._clicks_seen[name]) * self.config.position_step)
            self._clicks_seen[name] = clicks
        if self._poll_gamepad(dt):
            return "gamepad"
        if self.meshcat.GetButtonClicks(self.stop_button) > 0:
            return "button"
        return None

    # --- recording ---------------------------------------------------------------------------------
    def record(self, duration: float | None = None, path=None, html=None, on_sample=None) -> TeleopRecording:
        """Run the station until "Stop recording" (or ``duration`` simulated seconds) and sample it.

        The executed endpoint pose is sampled every ``config.sample_period`` (50 ms) from the start,
        which becomes ``t = 0``.  The simulator is paced at ``config.target_realtime_rate``.
        ``path``: also save the demonstration there (``.csv``/``.npz``); ``html``: also write a
        Meshcat HTML replay; ``on_sample(recorder, k)``: called after sample ``k`` (scripting, tests).
        Ctrl-C ends the recording like the stop button.  Calling ``record`` again continues the same
        simulation from where the last recording stopped (its demonstration starts at ``t = 0`` again).
        """
        c, side = self.config, self.config.side
        if duration is not None and (not np.isfinite(duration) or duration < 2 * c.sample_period):
            raise field_error(ParameterError, "duration", duration,
                              f"must be at least two samples ({2 * c.sample_period} s) or None")
        self.meshcat.AddButton(self.stop_button, STOP_KEY)  # re-adding resets its click count
        self.meshcat.Delete(PATH)  # the last recording's path
        if html is not None:
            start_recording(self.meshcat, set_visualizations_while_recording=True)  # the operator sees the arm
        self.simulator.set_target_realtime_rate(c.target_realtime_rate)
        t0, wall0 = self.context.get_time(), time.perf_counter()
        n_max = None if duration is None else round(duration / c.sample_period)
        every = max(1, round(c.log_period / c.sample_period))
        redraw = max(1, round(PATH_REDRAW / c.sample_period))
        self.show_state("recording ... (the path is drawn as it is recorded)")
        rows: list[tuple] = []
        k, stopped = 0, None
        try:
            while True:
                rows.append(self._sample())
                if on_sample is not None:
                    on_sample(self, k)
                if k % every == 0 and k:
                    self._log_progress(k * c.sample_period, rows[-1], wall0)
                if k % redraw == 0 and k:
                    self._draw_path(rows, since=(k - redraw) * c.sample_period)
                if n_max is not None and k >= n_max:
                    stopped = "duration"
                    break
                stopped = self._poll(c.sample_period)
                if stopped:
                    break
                k += 1
                self.simulator.AdvanceTo(t0 + k * c.sample_period)
        except KeyboardInterrupt:
            stopped = "interrupt"
        wall = time.perf_counter() - wall0
        if len(rows) < 3:
            raise field_error(ParameterError, "duration", len(rows) * c.sample_period,
                              "recording stopped before three samples were taken")
        X, T, w, s = (np.array(v) for v in zip(*rows))
        demo = Demonstration(np.arange(len(rows)) * c.sample_period, positions=X[:, :3, 3],
                             orientations=X[:, :3, :3], name=f"teleop {side}")
        result = TeleopRecording(demo, T, w, s, stopped, wall)
        p_err, a_err = result.tracking_error()
        log.info("teleop: %d samples (%.2f s simulated, %.2f s wall), stopped by %s; final error %.1f mm / %.2f deg",
                 len(rows), demo.t[-1], wall, stopped, 1e3 * p_err[-1], np.degrees(a_err[-1]))
        if path is not None:
            result.save(path)
            log.info("teleop: wrote %s", path)
        saved = f"saved {path}" if path is not None else "not saved"
        self.show_state(f"stopped by {stopped} after {demo.t[-1]:.2f} s, {len(rows)} samples: {saved}")
        if html is not None:
            self.meshcat.StopRecording()
            self._draw_path(rows, t0=t0, recorded=True)  # the replay's path grows as it was recorded
            save_recording(self.meshcat, html)
        else:
            self._draw_path(rows)
        return result

    def _draw_path(self, rows, since: float = -np.inf, t0: float = 0.0, recorded: bool = False) -> None:
        """The recorded endpoint path of ``rows`` (samples from ``t = 0`` at the sample period, the
        recording's time being ``t0`` later); see :func:`draw_growing_tube`."""
        t = np.arange(len(rows)) * self.config.sample_period
        draw_growing_tube(self.meshcat, PATH, t0 + t, [r[0][:3, 3] for r in rows], PATH_RGBA,
                          since=t0 + since, recorded=recorded)

    def _sample(self) -> tuple:
        X_WE, X_target = self.endpoint(), self.target()
        # also into a recording (the replay's marker moves with the sliders)
        self.meshcat.SetTransform("teleop/target", X_target, self.context.get_time())
        status = np.array(self._eval(f"baxter.{self.config.side}.ik_status"), dtype=float)
        return X_WE.GetAsMatrix4(), X_target.GetAsMatrix4(), self.gripper_width(), status

    def _log_progress(self, t: float, row: tuple, wall0: float) -> None:
        err = np.linalg.norm(row[0][:3, 3] - row[1][:3, 3])
        wall = time.perf_counter() - wall0
        log.info("teleop t=%5.1f s  p_WE=(%.3f, %.3f, %.3f) m  target error %.1f mm  gripper %.3f m%s  rt %.2f",
                 t, *row[0][:3, 3], 1e3 * err, row[2], "  UNREACHABLE" if row[3][_UNREACHABLE] > 0.5 else "",
                 t / wall if wall > 0 else float("inf"))

    def close(self) -> None:
        """Remove the sliders, buttons, target marker, path and caption from Meshcat (the scene stays)."""
        self.sliders.Delete()
        self.meshcat.DeleteSlider(self.gripper_slider)
        self.meshcat.DeleteButton(self.toggle_button)
        self.meshcat.DeleteButton(self.stop_button)
        for name in self.nudge_buttons:
            self.meshcat.DeleteButton(name)
        self.meshcat.Delete("teleop")
        self.meshcat.Delete(CAPTION)

