"""Scripted demonstrations: the joystick operator executed on the station.

The operator's commanded poses (``operator.py``) drive the arm through differential IK in a
full contact simulation; the *executed* endpoint pose is sampled every 50 ms (the thesis's step,
3.2) into a :class:`~drake_dmp.demonstrations.types.Demonstration`, as the thesis extracted its
data from the simulator's monitor.
"""

from __future__ import annotations

import json
import logging
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from ..demonstrations.types import Demonstration
from ..errors import DemonstrationError, ScenarioError, UnreachableGoalError, field_error
from ..station.facts import FINGER_STROKE, JAW_GAP_CLOSED
from .control import PoseSource
from .geometry import SceneGeometry
from .operator import THESIS_STEP, OperatorConfig, OperatorSignal, drive
from .rig import TaskLog, build_rig
from .scene import scene_geometry, task_scene
from .specs import PUSHER_HALF, SHOULDER_XY, Tool, task_waypoints

log = logging.getLogger(__name__)
SETTLE = 1.0  # s simulated after the operator lets go


@dataclass(frozen=True)
class Segment:
    """One waypoint's stretch of a demonstration: it ends at ``t_end`` (s, demonstration time)."""

    t_end: float
    label: str
    gripper: float | None = None


@dataclass
class Recording:
    demo: object            # Demonstration
    signal: OperatorSignal  # what the operator commanded
    log: TaskLog            # what the station executed
    geometry: SceneGeometry
    side: str
    segments: list[Segment]


def task_tool(side: str, X0) -> Tool:
    """The tool description for arm ``side`` starting at endpoint pose ``X0``."""
    R0 = X0.rotation().matrix()
    closed = JAW_GAP_CLOSED[side]
    return replace(Tool(), preferred_yaw=float(np.arctan2(R0[1, 0], R0[0, 0])), pusher_half=PUSHER_HALF[side],
                   start=tuple(float(v) for v in X0.translation()),
                   shoulder_xy=SHOULDER_XY[side], closed_width=closed, open_width=closed + 2 * FINGER_STROKE)


def segments_of(signal: OperatorSignal, waypoints) -> list[Segment]:
    """Where the operator moved on from each waypoint (after its pause), in signal time."""
    ends = [float(signal.t[i]) for i in np.flatnonzero(np.diff(signal.waypoint) != 0)] + [float(signal.t[-1])]
    return [Segment(t, wp.label, wp.gripper) for t, wp in zip(ends, waypoints)]


def save_segments(segments: list[Segment], path) -> None:
    Path(path).write_text(json.dumps([asdict(s) for s in segments]))


def load_segments(path) -> list[Segment] | None:
    """The segments saved beside a demonstration, None when there is no such file."""
    p = Path(path)
    if not p.exists():
        return None
    try:
        return [Segment(**d) for d in json.loads(p.read_text(encoding="utf-8"))]
    except (UnicodeDecodeError, json.JSONDecodeError, TypeError) as exc:
        why = " ".join(str(exc).split())
        raise field_error(DemonstrationError, "segments", str(p), f"not a segments JSON file ({why})") from None


def arm_side(geometry: SceneGeometry) -> str:
    """The arm on the target's side of the table (Baxter's left is +y)."""
    return "left" if geometry.target.center_xy[1] >= 0.0 else "right"


def task_arm(scenario) -> str:
    """The arm that does the task: one of the scenario's ``baxter.active_arms`` (the station only
    drives those), the one on the target's side (:func:`arm_side`) when both are active."""
    active = tuple(scenario.baxter.active_arms)
    preferred = arm_side(scene_geometry(scenario))
    return preferred if preferred in active else active[0]


def check_reachable(probe, task: str, waypoints) -> None:
    """Every waypoint of ``task`` within reach of the probe rig's arm (station IK, joint limits).

    The station's scenario validation checks the cubes and the target area gripper-down for the
    active arms; a task's waypoints (behind a cube, above it) go further.  An unreachable one means
    the task cannot be done with this arm: a :class:`ScenarioError` naming ``baxter.active_arms``.
    """
    q = None
    for wp in waypoints:
        try:
            q = probe.solve_ik(RigidTransform(RotationMatrix(np.asarray(wp.R)), np.asarray(wp.p, dtype=float)), q)
        except UnreachableGoalError as exc:
            raise field_error(ScenarioError, "baxter.active_arms", list(probe.scenario.baxter.active_arms),
                              f"{task} cannot be done with the {probe.side} arm: waypoint "
                              f"'{wp.label}' is out of reach ({exc})") from exc


def record(task: str, scenario, seed: int, tool: Tool | None = None, config: OperatorConfig | None = None,
           meshcat=None, recording=False) -> Recording:
    """Record a scripted demonstration of ``task`` on ``scenario`` (different per ``seed``)."""
    scenario = task_scene(task, scenario)
    geometry = scene_geometry(scenario)
    side = task_arm(scenario)
    probe = build_rig(scenario, side)
    X0 = probe.endpoint_pose()
    tool = tool or task_tool(side, X0)
    waypoints = task_waypoints(task, geometry, tool)
    check_reachable(probe, task, waypoints)
    signal = drive(X0.translation(), X0.rotation().matrix(), waypoints, seed, config)
    gripper = open_gripper(probe, side) if task == "reach" else None
    if np.any(np.isfinite(signal.gripper)):
        closed = probe.station.gripper_closed(side)
        widths = np.where(np.isfinite(signal.gripper), signal.gripper, closed)
        gripper = (signal.t, widths)
    rig = build_rig(scenario, side, PoseSource(signal.t, signal.p, signal.R), gripper=gripper, meshcat=meshcat)
    log.info("%s demonstration (seed %d): %d operator steps, %.1f s", task, seed, len(signal.t), signal.t[-1])
    run = rig.run(signal.t[-1] + SETTLE,
                  record=meshcat if recording else None)
    step = run.endpoint.decimated(THESIS_STEP)
    demo = Demonstration(step.t, positions=step.positions, orientations=step.orientations,
                         name=f"{task} seed {seed}")
    return Recording(demo, signal, run, geometry, side, segments_of(signal, waypoints))


def open_gripper(rig, side: str):
    """A gripper schedule holding the jaw fully open (grasp-ready)."""
    return (np.array([0.0]), np.array([rig.station.gripper_open(side)]))

