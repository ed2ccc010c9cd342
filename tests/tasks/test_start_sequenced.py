"""Push tasks from a perturbed start: the sequenced segment DMPs put the first push on the cube's
face centre line whatever the start (no simulation), and ``execute`` chooses that path."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydrake.math import RigidTransform, RotationMatrix

from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.tasks.demonstrator import segments_of
from drake_dmp.tasks.execution import ExecutionOptions, offset_pose, runs_sequenced
from drake_dmp.tasks.geometry import Rect, SceneGeometry
from drake_dmp.tasks.operator import drive
from drake_dmp.tasks.perturbations import Perturbation
from drake_dmp.tasks.sequence import plan_sequence, split
from drake_dmp.tasks.specs import PUSHER_HALF, Tool, task_cubes, task_waypoints

#: A scene other than the default one: the first push leg runs along world y.
GEOM = SceneGeometry(table_top_z=0.78, table=Rect((0.75, 0.0), (0.3, 0.6)), cube_size=(0.045, 0.028, 0.045),
                     cubes_xy=((0.65, 0.1), (0.65, -0.1)), target=Rect((0.8, -0.35), (0.075, 0.075)))
RIGHT = Tool(pusher_half=PUSHER_HALF["right"], preferred_yaw=0.75 * np.pi)
P0 = np.array([0.55, -0.45, 1.0])


@pytest.fixture(scope="module", params=["push-one", "push-two"])
def demonstrated(request):
    """A task's demonstration on GEOM from the operator's signal, its segments and waypoints."""
    task = request.param
    waypoints = task_waypoints(task, GEOM, RIGHT)
    signal = drive(P0, np.asarray(waypoints[0].R), waypoints, seed=0)
    demo = Demonstration(signal.t, positions=signal.p, orientations=signal.R, name=task)
    return task, demo, segments_of(signal, waypoints), waypoints


#: The start set's bounds (thesis 3.2.3): half the cube's size on each axis, 5 deg on each angle.
OFFSETS = st.tuples(*[st.floats(-0.5 * s, 0.5 * s) for s in GEOM.cube_size],
                    *[st.floats(-np.radians(5.0), np.radians(5.0))] * 3)


@settings(max_examples=6, deadline=None)
@given(offset=OFFSETS)
def test_first_push_starts_on_the_face_centre_line_from_any_start(demonstrated, offset):
    task, demo, segments, waypoints = demonstrated
    X0 = offset_pose(RigidTransform(RotationMatrix(np.asarray(waypoints[0].R)), P0), offset)
    t, p, _, _ = plan_sequence(task, demo, segments, GEOM, RIGHT, X0, cubes=task_cubes(task, GEOM))
    assert np.linalg.norm(p[0] - X0.translation()) < 1e-9  # the first segment starts at the start
    k = next(i for i, w in enumerate(waypoints) if w.label.startswith("behind"))
    t_behind = np.cumsum([part.duration for part in split(demo, segments)])[k]
    behind = p[int(np.argmin(np.abs(t - t_behind)))]
    d = np.subtract(waypoints[k + 1].p, waypoints[k].p)[:2]
    d /= np.linalg.norm(d)
    centre = GEOM.cube_p(task_cubes(task, GEOM)[0])[:2]
    across = behind[:2] - centre
    assert abs(d[0] * across[1] - d[1] * across[0]) < 1e-3  # on the line through the cube's centre along d
    assert abs(behind[2] - waypoints[k].p[2]) < 1e-3


OFFSET = Perturbation("start", 0, start_offset=(0.01, 0.0, 0.0, 0.0, 0.0, 0.0))


@pytest.mark.parametrize("task, pert, options, obstacles, expected", [
    ("push-one", OFFSET, {}, False, True),
    ("push-two", OFFSET, {}, False, True),
    ("push-one", OFFSET, {"whole_dmp": True}, False, False),   # the thesis's whole DMP on request
    ("push-one", OFFSET, {"coupling": True}, False, False),    # phase stopping acts on the whole DMP
    ("push-one", OFFSET, {}, True, True),                      # obstacles: the re-planned, coupled segments
    ("push-one", Perturbation(), {}, True, True),              # ... from the demonstrated start too
    ("push-one", Perturbation(), {}, False, False),            # the demonstrated start: the thesis's replay
    ("reach", OFFSET, {}, False, False),
    ("push-one", OFFSET, {"segments": None}, False, False),    # no segments to sequence
])
def test_execute_sequences_push_tasks_from_a_perturbed_start(task, pert, options, obstacles, expected):
    opts = ExecutionOptions(**{"segments": ["a segment"], **options})
    assert runs_sequenced(task, pert, opts, avoiding=obstacles, obstacles=obstacles) is expected



@pytest.fixture(scope="module")
def rising():
    """push-one demonstrated on GEOM from a start below the travel: its script rises first."""
    tool = dataclasses.replace(RIGHT, start=tuple(P0 - [0.0, 0.0, 0.15]))
    waypoints = task_waypoints("push-one", GEOM, tool)
    signal = drive(np.asarray(tool.start), np.asarray(waypoints[0].R), waypoints, seed=0)
    demo = Demonstration(signal.t, positions=signal.p, orientations=signal.R, name="push-one")
    return tool, demo, segments_of(signal, waypoints), waypoints


@settings(max_examples=6, deadline=None)
@given(offset=OFFSETS)
def test_the_sequenced_rise_goes_straight_up_from_the_actual_start(rising, offset):
    tool, demo, segments, waypoints = rising
    X0 = offset_pose(RigidTransform(RotationMatrix(np.asarray(waypoints[0].R)), np.asarray(tool.start)), offset)
    t, p, _, _ = plan_sequence("push-one", demo, segments, GEOM, tool, X0, cubes=task_cubes("push-one", GEOM))
    rise = p[t <= split(demo, segments)[0].duration]
    assert np.abs(rise[:, :2] - X0.translation()[:2]).max() < 5e-3  # straight up over the start, within the tremor
    assert rise[-1, 2] == pytest.approx(waypoints[1].p[2], abs=1e-3)
