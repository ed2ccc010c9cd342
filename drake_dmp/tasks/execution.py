"""Execute a learned DMP on the station and judge the run by measurement.

The thesis's execution (3.2): one DMP learned on the whole demonstration, its Drake Diagram wired
with ``dmp.pose`` into the arm's differential IK, simulated with contact; the start is the robot's
(possibly perturbed) initial endpoint pose, the goal the demonstrated one (moved with the cube for
``reach``).  A push task from a perturbed start runs the sequenced segment DMPs instead, the first
from that start (the thesis's whole DMP with ``whole_dmp``).  With ``coupling`` the tracking
error feeds ``dmp.coupling`` (phase stopping, Ijspeert et al. 2013).  A perturbed placement is
one override of the scenario; the DMP runs in the thesis's discrete mode, two steps per diff-IK
period, with only the task arm active.  A perturbation's ``move`` moves the cube (reach: the
plant's cube is set elsewhere mid-run) or the target area (the sequenced segments) during the
run, and the DMP's goal input follows it through the goal filter of :mod:`.moving`; the run is
judged against the scene after the move.
"""

from __future__ import annotations

import dataclasses as dc
import gc
import json
import logging
import time
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from ..dmp.learn import fit
from ..dmp.model import DmpModel
from ..dmp.phase import tau_for
from ..errors import ParameterError, UnreachableGoalError, field_error
from ..station.ik import arm_ik_guesses, connected_arm_ik
from ..station.scenario import (
    apply_overrides,
    box_obstacles,
    obstacle_overrides,
    placement_overrides,
    scenario_from_yaml,
)
from ..station.scene import OBSTACLE_PREFIX
from ..station.workspace import reach_margin
from ..systems.builder import build_dmp_diagram
from ..systems.playback import CoupledPositionDmp, DmpPlayback, fixed_step_rollout, playable
from . import success
from .control import CoupledPoseSource, PoseSource
from .demonstrator import open_gripper, task_arm, task_tool
from .geometry import SceneGeometry
from .moving import BodyGoal, goal_filter, move_body
from .perturbations import Perturbation
from .rig import Avoidance, TaskLog, build_rig
from .scene import scene_geometry, task_scene
from .sequence import plan_sequence
from .specs import REGRESSION, Tool, cube_slots, push_waypoints, spec, task_cubes

log = logging.getLogger(__name__)
SETTLE = 1.5  # s simulated after the DMP's duration
PHASE_STOP_GAIN = 400.0  # 1/m^2: a 5 cm lag halves the phase speed
#: ``execute``'s default DMP time mode: ``"control"`` runs the DMP Diagram in the thesis's discrete
#: fixed-step mode (2.13 / 2.21 / 2.23) at the scenario's diff-IK period divided by
#: :data:`CONTROL_SUBSTEPS`, so the controller, which samples it at its period, sees the fixed-step
#: solution at its own sample times; ``None`` integrates it as continuous state (error-controlled,
#: every plant step split into several derivative evaluations); a number is a step in seconds.
DMP_TIME_STEP = "control"
#: Thesis steps per diff-IK period (decisions: "Two DMP steps per diff-IK period").
CONTROL_SUBSTEPS = 2
#: Largest ``alpha_y_dot dt / tau`` accepted for the discrete mode (the step is stable below ~1.75
#: for the default gains, but its first-order lag grows with it); beyond it ``execute`` falls back
#: to continuous state.
MAX_STEP_RATIO = 0.2
#: A shorter reach for the cubes: the tool works between them.
CUBE_GAINS = {"braking": 5.0, "steering": 5.0, "influence": 0.01}
#: Gains of :func:`~drake_dmp.dmp.coupling.signed_distance_coupling` for the tool against the
#: scene's obstacles and against the cubes the running segment does not move (decisions:
#: "The unmoved cubes are obstacles by default"); ``"cubes": None`` leaves the cubes out.
AVOID_GAINS = {"obstacles": {"braking": 30.0, "steering": 30.0, "influence": 0.08}, "cubes": CUBE_GAINS}
#: Run the task with only the task arm active; the idle arm is held by its joint PD
#: (decisions: "Only the task arm is active").
TASK_ARM_ONLY = True


@dataclass
class Outcome:
    task: str
    success: bool
    reason: str
    cubes: list = field(default_factory=list)
    reach: object = None
    limits: object = None
    bad_contacts: list = field(default_factory=list)
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    log: TaskLog | None = None
    diagram: object = None
    feasible: bool = True
    warnings: list = field(default_factory=list)
    obstacle_contacts: list = field(default_factory=list)
    min_clearance: float | None = None

    def as_json(self) -> dict:
        """The outcome as JSON-ready values; a number that does not exist (no cube moved) is None.

        ``cube_errors`` are each cube's distance [m] from its own slot (``cube_slots``, world xy).
        """
        errs = [c.error_xy for c in self.cubes]
        return {
            "success": bool(self.success), "task": self.task, "reason": self.reason,
            "feasible": bool(self.feasible),
            "cube_errors": {c.name: c.error_xy for c in self.cubes},
            "cube_slots": {c.name: list(c.slot_xy) for c in self.cubes},
            "cube_error_max": max(errs) if errs else None,
            "cube_error_mean": float(np.mean(errs)) if errs else None,
            "cubes": [success.as_dict(c) for c in self.cubes],
            "reach": success.as_dict(self.reach) if self.reach else None,
            "joint_limits": success.as_dict(self.limits) if self.limits else None,
            "bad_contacts": [list(p) for p in self.bad_contacts],
            "obstacle_contacts": [list(p) for p in self.obstacle_contacts],
            "min_clearance": self.min_clearance,
            "sim_seconds": self.sim_seconds, "wall_seconds": self.wall_seconds,
            "realtime_factor": self.sim_seconds / self.wall_seconds if self.wall_seconds else None,
            "warnings": list(self.warnings),
        }


BASIS_PER_SECOND = 10.0


WHOLE_SCALING = "goal_shift"


def learn(demo, task: str, scaling: str | None = WHOLE_SCALING, thesis_counts: bool = False):
    """Fit the task's whole-demonstration DMP.

    ``scaling`` defaults to goal-shift (Hoffmann et al. 2009); ``"per_axis"`` is the thesis's
    ``diag(g - y0)`` (2.4).  The basis counts are the thesis's (3.2.1, 3.2.2) or
    :data:`BASIS_PER_SECOND` per second of demonstration, whichever is larger;
    ``thesis_counts=True`` takes the thesis's verbatim (decisions: "Task DMP scaling and basis counts").
    """
    s = spec(task)
    n, nr = s.n_basis, s.rotation_basis
    if not thesis_counts:
        per = int(np.ceil(BASIS_PER_SECOND * demo.duration))
        n, nr = max(n, per), max(nr, per)
    return fit(demo, n_basis=n, rotation_basis=nr, scaling=scaling, regression=REGRESSION)


def offset_pose(X: RigidTransform, offset) -> RigidTransform:
    """``X`` moved by ``(dx, dy, dz[, droll, dpitch, dyaw])`` in the world frame."""
    off = np.zeros(6)
    off[: len(offset)] = offset
    R = RotationMatrix(RollPitchYaw(off[3], off[4], off[5])) @ X.rotation()
    return RigidTransform(R, X.translation() + off[:3])


#: A demonstration starting farther than this from the arm (its initial endpoint, or outside its
#: measured reach) was most likely recorded with the other arm or in another scene.
START_WARN_DISTANCE = 0.10  # m


def start_warnings(demo, X0: RigidTransform, side: str, scenario) -> list[str]:
    """Why the demonstration may not suit arm ``side`` starting at ``X0`` (empty if it does)."""
    p0 = np.asarray(demo.positions[0], dtype=float)
    out = []
    d = float(np.linalg.norm(p0 - X0.translation()))
    if d > START_WARN_DISTANCE:
        out.append(f"the demonstration starts {100 * d:.0f} cm from the {side} arm's initial endpoint "
                   f"{np.round(X0.translation(), 3).tolist()}: recorded with another arm or scene? "
                   f"(drake-dmp teleop --side {side})")
    margin = reach_margin(side, p0[:2], float(p0[2]), scenario.baxter.base_height)
    if margin < -START_WARN_DISTANCE:
        out.append(f"the demonstration starts {100 * -margin:.0f} cm outside the {side} arm's measured reach")
    return out


def path_warnings(task: str, pert: Perturbation, segments, sequenced: bool, coupling: bool) -> list[str]:
    """What the chosen execution path cannot honour of the request."""
    out = []
    moves = pert.moves_scene or pert.move is not None
    if not segments and ((moves and task != "reach") or task == "pick-place"):
        why = ("a placement (--cube-xy/--target-xy)" if pert.moves_scene else
               "a moving target" if pert.move is not None else "pick-place's gripper")
        out.append(f"{why} needs the demonstration's segments (its .segments.json sidecar; --model has none): "
                   "running the single whole-demonstration DMP with the demonstrated goal instead of the "
                   "sequenced segment DMPs")
    if coupling and sequenced:
        out.append("phase stopping (--phase-stop) acts on the whole-demonstration DMP's phase; the sequenced "
                   "segment DMPs run without it")
    return out


def dmp_step(model, scenario, time_step=DMP_TIME_STEP) -> float | None:
    """The DMP Diagram's ``time_step`` for ``execute``: ``None`` (continuous) or a step in seconds.

    ``"control"`` is the scenario's ``control.diff_ik_period / CONTROL_SUBSTEPS``.  A step whose
    ``alpha_y_dot dt / tau`` exceeds :data:`MAX_STEP_RATIO` for any part of the model (a short
    demonstration: small ``tau``) falls back to continuous state, with a log line.
    """
    if time_step is None:
        return None
    if time_step == "control":
        dt = float(scenario.control.diff_ik_period) / CONTROL_SUBSTEPS
    else:
        try:
            dt = float(time_step)
        except (TypeError, ValueError):
            dt = float("nan")
    if not (np.isfinite(dt) and dt > 0.0):
        raise field_error(ParameterError, "dmp_time_step", time_step, "must be 'control', None or a positive step")
    tau = tau_for(model.duration, model.phase_horizon)
    parts = [p for p in (model.translation, model.orientation) if p is not None]
    gains = [a.gains for p in parts for a in (getattr(p, "axes", None) or [p])]
    ratio = max(g.alpha_y_dot for g in gains) * dt / tau
    if ratio > MAX_STEP_RATIO:
        log.info("DMP step %.3g s: alpha_y_dot dt / tau = %.3g > %.3g, running the DMP continuously",
                 dt, ratio, MAX_STEP_RATIO)
        return None
    return dt


def command_dmp(model, X0: RigidTransform, goal, R_goal, scenario, coupling: bool = False,
                dmp_time_step=DMP_TIME_STEP, goal_port: bool = False):
    """The whole-demonstration DMP's Diagram as ``execute`` wires it: from the endpoint pose ``X0``
    to ``(goal, R_goal)``, phase stopping with ``coupling``, time mode from :func:`dmp_step`,
    the ``dmp.goal`` input exported with ``goal_port``."""
    return build_dmp_diagram(model, start=X0.translation(), goal=goal, start_orientation=X0.rotation().matrix(),
                             goal_orientation=R_goal, phase_stop_gain=PHASE_STOP_GAIN if coupling else 0.0,
                             time_step=dmp_step(model, scenario, dmp_time_step), goal_port=goal_port)


def start_configuration(probe, start_offset) -> np.ndarray:
    """The task arm's angles at the initial endpoint pose moved by ``start_offset`` (see :func:`offset_pose`),
    in a configuration connected to the initial one (:func:`~drake_dmp.station.ik.connected_arm_ik`,
    with the station's further guesses :func:`~drake_dmp.station.ik.arm_ik_guesses`).

    Raises :class:`UnreachableGoalError` when no configuration within the joint limits reaching
    the pose is connected to the initial one: from those the task's motion cannot be followed.
    """
    return connected_arm_ik(probe.station, probe.side, offset_pose(probe.endpoint_pose(), start_offset),
                            guesses=arm_ik_guesses(probe.station, probe.side))


@dataclass(frozen=True)
class ExecutionOptions:
    """How :func:`execute` runs a task, beside the task, scene, model and perturbation.

    ``shove``: ``(body_name, force_W, t0, t1)``; ``coupling``: phase stopping; ``meshcat`` and
    ``html``: record the run for a replay; ``segments``: the demonstration's segments (for the
    sequenced execution); ``dmp_time_step``: see :func:`dmp_step`; ``video``: a frame sink
    (``camera`` and ``add(rgb)``, e.g. :class:`drake_dmp.reports.video.VideoWriter`) filmed by a
    VTK camera during the run; ``follow_goal``: with a perturbation's ``move``, the DMP's goal
    follows the moved cube or target (False keeps the goal of the start: the static baseline);
    ``avoid``: keep the tool clear of the scene's obstacles and of the cubes a segment does not
    move through the DMP's ``dmp.coupling_acceleration`` (:func:`avoidance_schedule`), with
    ``avoid_gains`` (default :data:`AVOID_GAINS`); ``on_plan``: called before the run with the
    endpoint positions ``(T, 3)`` the command plans (the DMP's rollout from the actual start, or
    the sequenced segments), e.g. to draw them; ``playback``: a DMP nothing is coupled to (no
    phase stopping, obstacle coupling or moving goal) in the discrete mode runs as its own
    fixed-step rollout (:class:`~drake_dmp.systems.playback.DmpPlayback`, the same poses) instead
    of as a Diagram beside the plant, and one whose only feedback is the obstacle coupling as
    :class:`~drake_dmp.systems.playback.CoupledPositionDmp` (its position in C++, the same
    poses); ``whole_dmp``: a push task from a perturbed start runs the thesis's one
    whole-demonstration DMP instead of the sequenced segment DMPs (see
    :func:`runs_sequenced`).
    """

    shove: tuple | None = None
    coupling: bool = False
    meshcat: object = None
    html: object = None
    segments: list | None = None
    dmp_time_step: object = DMP_TIME_STEP
    video: object = None
    follow_goal: bool = True
    avoid: bool = True
    avoid_gains: dict | None = None
    on_plan: object = None
    playback: bool = True
    whole_dmp: bool = False


@dataclass
class _Setup:
    """A task's scene before and after its perturbation, and the arm's start."""

    scenario: object         # the demonstrated scene (push-two's cubes moved, see task_scene)
    run_scenario: object     # the scene executed and judged: the perturbation as an override
    geometry0: SceneGeometry
    geometry: SceneGeometry
    side: str
    goal: np.ndarray
    R_goal: np.ndarray
    after: SceneGeometry | None = None  # the scene after the perturbation's move (judged)
    t_move: float = np.inf              # when it moves [s]


def execute(task: str, scenario, model, demo, perturbation: Perturbation | None = None,
            options: ExecutionOptions | None = None, **option_fields) -> Outcome:
    """Run ``model`` (learned on ``demo``, recorded on ``scenario``) under ``perturbation``.

    With the demonstration's ``segments`` and a moved scene, a push task's perturbed start or
    obstacles, or for pick-place, whose gripper acts between segments, the motion is the sequence
    of re-targeted segment DMPs of ``sequence.py`` (:func:`runs_sequenced`; coupled to the
    obstacles and the unmoved cubes as the whole DMP is); otherwise the whole-demonstration DMP's
    Diagram, as the thesis does.

    Parameters
    ----------
    task, scenario, model, demo
        The task name, the loaded scenario the demonstration was recorded on, the learned model
        and the demonstration.
    perturbation
        Start offset and placement (default: none).
    options, option_fields
        An :class:`ExecutionOptions`, or its fields as keywords.

    Returns
    -------
    Outcome
        The verdict with every check's numbers, the log and the simulated diagram.
    """
    opts = dc.replace(options or ExecutionOptions(), **option_fields)
    pert = perturbation or Perturbation()
    if "infeasible" in pert.notes:  # a perturbation the scene does not allow (validate.make_cases)
        return Outcome(task, False, f"infeasible perturbation: {pert.notes['infeasible']}", feasible=False)
    gc.collect()  # frees earlier runs' diagrams (reference cycles; decisions: "Long runs")
    setup = _setup(task, scenario, demo, pert)
    side = setup.side
    probe = build_rig(setup.run_scenario, side)
    X0, q_start = probe.endpoint_pose(), None
    if any(pert.start_offset):
        try:
            q_start = start_configuration(probe, pert.start_offset)
        except UnreachableGoalError as exc:
            return Outcome(task, False, f"infeasible start: {exc}", feasible=False)
        X0 = probe.endpoint_pose(q_start)
    gains = AVOID_GAINS if opts.avoid_gains is None else opts.avoid_gains
    avoiding = opts.avoid and (bool(setup.run_scenario.obstacles)
                               or (spec(task).n_cubes > 1 and gains.get("cubes") is not None))
    sequenced = runs_sequenced(task, pert, opts, avoiding, bool(setup.run_scenario.obstacles))
    warnings = start_warnings(demo, probe.endpoint_pose(), side, setup.scenario)
    warnings += path_warnings(task, pert, opts.segments, sequenced, opts.coupling)
    for w in warnings:
        log.warning("%s: %s", task, w)
    coupled = opts.coupling or avoiding or _follows_cube(task, setup, opts)
    mode = "sequenced" if sequenced else "closed loop" if coupled else "open loop"
    command, gripper, motion_time = _command(task, demo, model, setup, probe, X0, opts, mode, avoiding)
    if opts.on_plan is not None:
        opts.on_plan(command.positions if sequenced else model.rollout(
            start=X0.translation(), goal=setup.goal, start_orientation=X0.rotation().matrix(),
            goal_orientation=setup.R_goal).positions)
    moves_cube = task == "reach" and setup.after is not None
    follow = _goal_follower(command, setup, task) if _follows_cube(task, setup, opts) and not sequenced else None
    avoid = (Avoidance(avoidance_schedule(task, setup.geometry0, opts.segments, task_tool(side, probe.endpoint_pose())),
                       gains) if avoiding else None)
    rig = build_rig(setup.run_scenario, side, command, gripper=gripper, shove=opts.shove, meshcat=opts.meshcat,
                    coupling=opts.coupling, video=opts.video, goal=follow, avoid=avoid)
    events = [(setup.t_move, _cube_mover(rig, setup, task))] if moves_cube else []
    run, wall = _simulate(rig, _run_time(motion_time, opts), q_start,
                          opts.meshcat if opts.html is not None else None, events)
    out = judge(task, run, setup.after or setup.geometry, rig, side,
                goal_height=_grasp_height(demo, setup.geometry0, task), cubes=task_cubes(task, setup.geometry0))
    out.sim_seconds, out.wall_seconds, out.log, out.diagram = float(run.t[-1]), wall, run, rig.diagram
    out.warnings = warnings
    return out


#: The tasks that run from a perturbed start as the sequenced segment DMPs (unless
#: ``ExecutionOptions.whole_dmp``): their pushes need the tool on the cube's face centre line,
#: which the whole-demonstration DMP misses by part of the start offset (decisions: "Push tasks
#: from a perturbed start run the sequenced segment DMPs").
SEQUENCED_STARTS = ("push-one", "push-two")


def runs_sequenced(task: str, pert: Perturbation, opts: ExecutionOptions, avoiding: bool,
                   obstacles: bool) -> bool:
    """Whether ``execute`` runs the sequenced segment DMPs (else the whole-demonstration DMP).

    It needs the demonstration's segments; then a moved scene re-plans them (the segments take
    the coupling the whole DMP would: :class:`~.control.CoupledPoseSource`), pick-place runs
    them (its gripper acts between segments) unless it avoids something on the demonstrated scene
    (the whole DMP, its gripper acting at the demonstrated segment ends, as the obstacle set was
    measured), and a push task starting away from the demonstrated start or among obstacles runs
    them (re-planned for the scene: :func:`~.specs.push_waypoints` orders the legs so that the
    wrist keeps clear of the obstacles) unless ``opts.whole_dmp`` or phase stopping ask for the
    whole DMP.
    """
    if not opts.segments:
        return False
    if pert.moves_scene or (pert.move is not None and task != "reach"):
        return True
    if task == "pick-place":
        return not avoiding
    return (task in SEQUENCED_STARTS and (any(pert.start_offset) or obstacles) and not opts.whole_dmp
            and not opts.coupling)


def _setup(task: str, scenario, demo, pert: Perturbation) -> _Setup:
    """The perturbed scene as one override of the demonstrated one, and the demonstrated goal."""
    scenario = task_scene(task, scenario)
    geometry0 = scene_geometry(scenario)
    side = task_arm(scenario)
    overrides = placement_overrides(scenario, cubes_xy=_full_cubes(geometry0, task, pert.cubes_xy),
                                    target_xy=pert.target_xy) if pert.moves_scene else ""
    if pert.obstacles:
        overrides += "\n" + obstacle_overrides(scenario, box_obstacles(pert.obstacles))
    if TASK_ARM_ONLY:
        overrides += f"\nbaxter: {{active_arms: [{side}]}}\n"
    if pert.move is not None and task != "reach":  # the target area is drawn where it ends up
        start_xy = geometry0.target.center_xy if pert.target_xy is None else pert.target_xy
        overrides += "\n" + placement_overrides(scenario, target_xy=np.add(start_xy, pert.move[1:]))
    run_scenario = apply_overrides(scenario, overrides, check_target=pert.target_xy is None)
    geometry = scene_geometry(run_scenario)
    goal = np.asarray(demo.positions[-1], dtype=float)
    k = task_cubes(task, geometry0)[0]
    if task == "reach" and pert.cubes_xy:
        goal = moved_goal(goal, geometry0.cube_p(k), geometry.cube_p(k))
    setup = _Setup(scenario, run_scenario, geometry0, geometry, side, goal,
                   np.asarray(demo.orientations[-1], dtype=float))
    if pert.move is not None:
        setup.t_move = float(pert.move[0]) * float(demo.duration)
        if task == "reach":
            xy = list(geometry.cubes_xy)
            xy[k] = tuple(np.add(xy[k], pert.move[1:]))
            setup.after = geometry.with_cubes(xy)
        else:
            setup.after = geometry
            setup.geometry = geometry.with_target(np.subtract(geometry.target.center_xy, pert.move[1:]))
    return setup


def moved_goal(goal, p_WC0, p_WC) -> np.ndarray:
    """The reach goal ``goal`` (demonstrated at the cube position ``p_WC0``) for the cube at ``p_WC``:
    moved with the cube on the table (its height is the table's, whatever ``p_WC`` says)."""
    d = np.asarray(p_WC, dtype=float) - np.asarray(p_WC0, dtype=float)
    return np.asarray(goal, dtype=float) + np.array([d[0], d[1], 0.0])


def _follows_cube(task: str, setup: _Setup, opts: ExecutionOptions) -> bool:
    """Whether the reach DMP's goal follows a cube that moves during the run."""
    return task == "reach" and setup.after is not None and opts.follow_goal


def _goal_follower(command, setup: _Setup, task: str):
    """The rig's ``goal`` wiring for a reach whose cube moves: the cube's measured pose, the goal
    at it (:func:`moved_goal`) and the goal filter (at the DMP's step) into ``dmp.goal``."""
    k = task_cubes(task, setup.geometry0)[0]
    name, p_WC0 = setup.geometry.cube_names[k], setup.geometry.cube_p(k)

    def wire(builder, station):
        goal = builder.AddSystem(BodyGoal(lambda p_WC: moved_goal(setup.goal, p_WC0, p_WC)))
        filt = builder.AddSystem(goal_filter(setup.goal, time_step=command.time_step))
        builder.Connect(station.output_port(f"cube.{name}.X_WC"), goal.pose_port)
        builder.Connect(goal.goal_port, filt.get_input_port())
        return filt.get_output_port()

    return wire


def _cube_mover(rig, setup: _Setup, task: str):
    """The event moving the reach cube to its place after the move."""
    k = task_cubes(task, setup.geometry0)[0]
    return move_body(rig.station.scene.cube_bodies[setup.geometry.cube_names[k]], setup.after.cubes_xy[k])


def _run_time(motion_time: float, opts: ExecutionOptions) -> float:
    """Seconds simulated: the motion, then :data:`SETTLE` (3 s more with phase stopping)."""
    return motion_time + SETTLE + (3.0 if opts.coupling else 0.0)


def playback_dmp(model, X0: RigidTransform, goal, R_goal, scenario, end_time: float,
                 dmp_time_step=DMP_TIME_STEP) -> DmpPlayback | None:
    """The open-loop :func:`command_dmp` as its fixed-step rollout up to ``end_time`` [s], or None
    when it would run continuously (:func:`dmp_step`) or the model is not a full pose."""
    dt = dmp_step(model, scenario, dmp_time_step)
    if dt is None or not playable(model):
        return None
    return DmpPlayback(fixed_step_rollout(model, X0.translation(), goal, X0.rotation().matrix(), R_goal, dt,
                                          end_time), dt)


def coupled_position_dmp(model, X0: RigidTransform, goal, R_goal, scenario, end_time: float,
                         dmp_time_step=DMP_TIME_STEP) -> CoupledPositionDmp | None:
    """The closed-loop :func:`command_dmp` of a run whose only feedback is the obstacle coupling
    (no phase stopping, fixed goal), in C++ but for its coupling input
    (:class:`~drake_dmp.systems.playback.CoupledPositionDmp`, the same poses), tabulated up to
    ``end_time`` [s]; None when it would run continuously (:func:`dmp_step`) or the model is not
    a full pose."""
    dt = dmp_step(model, scenario, dmp_time_step)
    if dt is None or not playable(model):
        return None
    return CoupledPositionDmp(model, X0.translation(), goal, X0.rotation().matrix(), R_goal, dt, end_time)


def _command(task: str, demo, model, setup: _Setup, probe, X0, opts: ExecutionOptions, mode: str,
             avoiding: bool = False):
    """The pose source of the run, its gripper schedule and the motion's duration; ``mode`` is
    ``"sequenced"`` (the segment DMPs, taking the obstacle coupling if ``avoiding``), ``"open
    loop"`` or ``"closed loop"`` (the whole DMP)."""
    side = setup.side
    gripper = open_gripper(probe, side) if task == "reach" else None
    if mode != "sequenced":
        command, end = None, _run_time(model.duration, opts)
        if mode == "open loop" and opts.playback:
            command = playback_dmp(model, X0, setup.goal, setup.R_goal, setup.run_scenario, end, opts.dmp_time_step)
        elif opts.playback and not opts.coupling and not _follows_cube(task, setup, opts):
            command = coupled_position_dmp(model, X0, setup.goal, setup.R_goal, setup.run_scenario, end,
                                           opts.dmp_time_step)
        if command is None:
            command = command_dmp(model, X0, setup.goal, setup.R_goal, setup.run_scenario, opts.coupling,
                                  opts.dmp_time_step, goal_port=_follows_cube(task, setup, opts))
        if spec(task).uses_gripper and opts.segments:
            gripper = segment_gripper(opts.segments, probe.station.gripper_closed(side))
        return command, gripper, model.duration
    tool = task_tool(side, probe.endpoint_pose())
    moved = (setup.t_move, setup.after) if setup.after is not None and opts.follow_goal else None
    t, p, R, (gt, gw), *parts = plan_sequence(task, demo, opts.segments, setup.geometry, tool, X0,
                                              cubes=task_cubes(task, setup.geometry0), moved=moved,
                                              with_parts=avoiding)
    if len(gt):
        closed = probe.station.gripper_closed(side)
        gripper = (np.concatenate([[0.0], gt]), np.concatenate([[closed], gw]))
    if avoiding:
        dt = float(setup.run_scenario.control.diff_ik_period) / CONTROL_SUBSTEPS
        return CoupledPoseSource(t, p, R, parts[0], dt), gripper, float(t[-1])
    return PoseSource(t, p, R), gripper, float(t[-1])


def segment_gripper(segments, closed: float):
    """The demonstration's gripper schedule ``(times, widths)``: closed at 0, each segment's command at its end."""
    ends = [(s.t_end, s.gripper) for s in segments if s.gripper is not None]
    return (np.array([0.0] + [t for t, _ in ends]), np.array([closed] + [w for _, w in ends]))


def avoidance_schedule(task: str, geometry, segments, tool) -> list[tuple[float, tuple[str, ...]]]:
    """``[(t_end, names of the cubes moved until t_end)]`` of the whole-demonstration DMP: the
    task's cubes throughout, or for a task moving several, each cube during its own push
    segments (by the operator's script on the demonstrated scene), the others being obstacles."""
    cubes = task_cubes(task, geometry)
    names = geometry.cube_names
    everything = [(np.inf, tuple(names[k] for k in cubes))]
    if len(cubes) == 1 or not segments:
        return everything
    lead = 0 if tool.start is None else 1  # the rise
    counts = [len(push_waypoints(geometry, tool, k, slot)) for k, slot in cube_slots(task, geometry, cubes).items()]
    if lead + sum(counts) != len(segments):
        log.warning("%s: %d segments for %d scripted waypoints: every task cube is free of coupling",
                    task, len(segments), lead + sum(counts))
        return everything
    ends = lead + np.cumsum(counts) - 1
    return [(float(segments[j].t_end) if i < len(cubes) - 1 else np.inf, (names[k],))
            for i, (j, k) in enumerate(zip(ends, cubes))]


def _simulate(rig, duration: float, q_start, meshcat, events=()):
    """Run the rig for ``duration`` s (recording into ``meshcat`` if given, with the ``events`` of
    :meth:`~.rig.Rig.run`); (log, wall seconds)."""
    wall = time.perf_counter()
    run = rig.run(duration, q_arm0=q_start, record=meshcat, events=events)
    return run, time.perf_counter() - wall


def check_cubes_xy(task: str, geometry, cubes_xy) -> None:
    """``--cube-xy`` gives at most one position per cube the task moves (more would be dropped)."""
    n = len(task_cubes(task, geometry))
    if len(cubes_xy) > n:
        raise field_error(ParameterError, "--cube-xy", [list(c) for c in cubes_xy],
                          f"{task} moves {n} cube(s), got {len(cubes_xy)} positions")


def _full_cubes(geometry, task: str, cubes_xy):
    """All cubes' xy with the task's cubes moved to ``cubes_xy`` (others stay)."""
    check_cubes_xy(task, geometry, cubes_xy)
    xy = [list(c) for c in geometry.cubes_xy]
    for k, new in zip(task_cubes(task, geometry), cubes_xy):
        xy[k] = list(new)
    return xy


def _grasp_height(demo, geometry, task) -> float:
    if task != "reach":
        return Tool().grasp_depth
    k = task_cubes(task, geometry)[0]
    return float(demo.positions[-1][2] - geometry.cube_p(k)[2])


def judge(task: str, run: TaskLog, geometry, rig, side: str, goal_height: float, cubes=None) -> Outcome:
    """All success checks on a run's log (for the task's ``cubes``, by index)."""
    ks = task_cubes(task, geometry) if cubes is None else list(cubes)
    cubes = []
    lower, upper = rig.baxter.position_limits(side)
    limits = success.check_joint_limits(run.q, lower, upper, names=rig.baxter.arm_joint_names[side])
    robot = {rig.plant.get_body(b).name() for b in rig.plant.GetBodyIndices(rig.baxter.model_instance)}
    fingers = {b for b in robot if "finger" in b}
    bad = success.forbidden_contacts(run.contacts, robot, fingers, ["world"])
    reach = None
    names = list(geometry.cube_names)
    if task == "reach":
        k = ks[0]
        reach = success.check_reach(run.endpoint.poses[-1], geometry.cube_p(k), geometry.cubes_yaw[k],
                                    run.cubes[names[k]].positions[-1],
                                    geometry, height=goal_height)
        ok, reason = reach.ok, "" if reach.ok else "endpoint not grasp-ready at the cube"
    else:
        for k, slot in cube_slots(task, geometry, ks).items():
            cube = run.cubes[names[k]]
            cubes.append(success.check_cube(names[k], cube.positions[-1], cube.orientations[-1],
                                            geometry, slot_xy=slot))
        ok = all(c.ok for c in cubes)
        reason = "" if ok else "cube not in the target area: " + ", ".join(f"{c.name} ({c.failure})" for c in cubes if not c.ok)
    if not limits.ok:
        ok, reason = False, f"joint limit: {limits.worst_joint} by {limits.worst_violation:.4f}"
    if bad:
        ok, reason = False, f"arm-table contact: {bad}"
    touched = obstacle_contacts(run)
    if touched:
        ok, reason = False, f"obstacle contact: {touched}"
    clearance = None if run.clearance is None or not len(run.clearance) else float(run.clearance[:, 1].min())
    return Outcome(task, bool(ok), reason, cubes, reach, limits, bad, obstacle_contacts=touched,
                   min_clearance=clearance)


def obstacle_contacts(run: TaskLog) -> list[tuple[str, str]]:
    """The logged pairs touching an obstacle: contacts with an ``obstacle_<name>`` body (the robot or
    a cube), and the robot bodies the clearance monitor saw at distance <= 0."""
    pairs = {p for p in run.contacts if any(label.startswith(OBSTACLE_PREFIX) for label in p)}
    return sorted(pairs | set(run.obstacle_touching))


def run_case(case) -> dict:
    """One validation case (see :mod:`.validate`), from what it carries: the scenario's and the
    model's text, the demonstration and segments, the perturbation; execute and judge."""
    inputs = case.inputs
    scenario = task_scene(case.task, scenario_from_yaml(inputs.scenario_yaml, f"{case.task} sweep scenario"))
    model = DmpModel.from_dict(json.loads(inputs.model_json))
    segments = list(inputs.segments) if inputs.segments is not None else None
    out = execute(case.task, scenario, model, inputs.demo, case.perturbation, segments=segments,
                  coupling=case.coupling, avoid=case.avoid, whole_dmp=case.whole_dmp)
    row = {"task": case.task, "set": case.set, "seed": case.seed, **out.as_json()}
    row.pop("cubes", None)
    row.pop("cube_slots", None)
    row["cube_errors"] = json.dumps(row["cube_errors"]) if row["cube_errors"] else ""  # one CSV cell
    row["warnings"] = " | ".join(row["warnings"])  # one CSV cell
    row["obstacle_contacts"] = " | ".join("-".join(p) for p in row["obstacle_contacts"])
    if out.reach is not None:  # reach has no cube error; its numbers are the reach check's
        row["reach_position_error"] = out.reach.position_error
        row["reach_pointing_error_deg"] = out.reach.pointing_error_deg
    return row
