"""Sequenced DMPs with goals relative to cube and target (Nemec & Ude 2012).

The thesis learns a complex motion as *one* DMP, which only generalises to a changed start: its
goal is the demonstration's end, wherever the cube now is.  To place cubes and targets where the
demonstration never put them, the demonstration is cut at the operator's waypoints (the segment
boundaries the scripted demonstrator knows), one DMP is learned per segment, and each segment is
re-targeted: its goal is the *same waypoint, recomputed relative to the new cube and target*
(``specs.task_waypoints`` of the new scene), its start the previous segment's end (so the joins
are continuous in pose; every segment starts and ends at rest, as the operator pauses at each
waypoint).  The segments use roto-dilation scaling (Ginesi et al. 2019), so a push demonstrated
along +x turns into the same push along the new direction instead of being stretched per axis.
Gripper commands happen at the segment ends where the demonstration had them.

When the scene changes during the run (``moved``: the target area moved at a given time), the
segment under way follows the new goal through its DMP's goal input and the goal filter
(:func:`.moving.follow_rollout`); the segments after it start with their re-targeted goals.
"""

from __future__ import annotations

import dataclasses as dc
import logging

import numpy as np

from ..demonstrations.types import Demonstration
from ..dmp.learn import fit
from ..dmp.phase import tau_for
from ..dmp.rollout import Movement
from ..errors import ParameterError, field_error
from .moving import follow_rollout
from .operator import THESIS_STEP
from .specs import REGRESSION, task_waypoints

log = logging.getLogger(__name__)
BASIS_PER_SECOND = 10.0
MIN_BASIS = 10


def split(demo, segments):
    """The demonstration cut at the segment ends: a list of Demonstrations, each from t = 0."""
    out, t0 = [], float(demo.t[0])
    for seg in segments:
        k = (demo.t >= t0 - 1e-9) & (demo.t <= seg.t_end + 1e-9)
        if k.sum() < 3:
            raise field_error(ParameterError, "segments", seg.label, "segment has fewer than 3 samples")
        t = demo.t[k]
        out.append(Demonstration(t - t[0], positions=demo.positions[k], orientations=demo.orientations[k],
                                 name=seg.label))
        t0 = float(t[-1])
    return out


def _waypoints(task: str, geometry, tool, cubes, n: int) -> list:
    """The ``n`` waypoints of ``task`` in ``geometry``; a ParameterError if the scene needs another count."""
    waypoints = task_waypoints(task, geometry, tool, cubes)
    if len(waypoints) != n:
        # a push leg the demonstration made can vanish in the new scene (the cube already within
        # min_leg of the goal along one axis): keep it as a push of a few mm
        waypoints = task_waypoints(task, geometry, tool, cubes, min_leg=0.0)
    if len(waypoints) != n:
        raise field_error(ParameterError, "placement", len(waypoints),
                          f"needs {len(waypoints)} segments, the demonstration has {n}")
    return waypoints


def plan_sequence(task: str, demo, segments, geometry, tool, X0, scaling: str = "rotodilation", cubes=None,
                  moved=None, with_parts: bool = False):
    """Commanded ``(t, p, R)`` samples and the gripper schedule for the new scene ``geometry``.

    ``X0`` is the robot's start (a RigidTransform); ``cubes`` the indices of the cubes to move;
    ``moved`` is ``(t_move, geometry_after)``: the scene changes to ``geometry_after`` at
    ``t_move`` seconds (see the module doc).  Raises ParameterError if the new scene needs
    a different number of waypoints than the demonstration had (e.g. a push leg vanished).
    ``with_parts`` adds a fifth item: ``[(t_start, translation part, tau)]`` of each segment's
    DMP (what :class:`.control.CoupledPoseSource` steps a coupling's response with).
    """
    if tool.start is not None:  # the rise starts where the robot does
        tool = dc.replace(tool, start=tuple(float(v) for v in X0.translation()))
    waypoints = _waypoints(task, geometry, tool, cubes, len(segments))
    t_move, after = (np.inf, None) if moved is None else moved
    later = waypoints if after is None else _waypoints(task, after, tool, cubes, len(segments))
    p, R = X0.translation(), X0.rotation().matrix()
    ts, ps, rs, grip_t, grip_w, parts = [], [], [], [], [], []
    t_off = 0.0
    for part, wp0, wp1 in zip(split(demo, segments), waypoints, later):
        n = max(MIN_BASIS, int(np.ceil(BASIS_PER_SECOND * part.duration)))
        model = fit(part, n_basis=n, rotation_basis=n, scaling=scaling, regression=REGRESSION)
        samples = max(3, round(part.duration / THESIS_STEP) + 1)
        wp = wp0 if t_off + part.duration <= t_move else wp1
        if t_off < t_move < t_off + part.duration and not np.allclose(wp0.p, wp1.p):
            movement = Movement(p, np.asarray(wp0.p), R, np.asarray(wp1.R), part.duration, samples)
            t, pos, rot = follow_rollout(model, movement, np.asarray(wp1.p), t_move - t_off)
        else:
            traj = model.rollout(start=p, goal=np.asarray(wp.p), start_orientation=R,
                                 goal_orientation=np.asarray(wp.R), duration=part.duration, samples=samples)
            t, pos, rot = traj.t, traj.positions, traj.orientations
        parts.append((t_off, model.translation, tau_for(part.duration, model.phase_horizon)))
        skip = 1 if ts else 0  # the join sample is the previous segment's last one
        ts += list(t[skip:] + t_off)
        ps += list(pos[skip:])
        rs += list(rot[skip:])
        t_off += float(t[-1])
        p, R = pos[-1], rot[-1]
        if wp.gripper is not None:
            grip_t.append(t_off)
            grip_w.append(wp.gripper)
        log.debug("segment %s: %.1f s, %d basis", wp.label, part.duration, n)
    plan = np.array(ts), np.array(ps), np.array(rs), (np.array(grip_t), np.array(grip_w))
    return (*plan, parts) if with_parts else plan
