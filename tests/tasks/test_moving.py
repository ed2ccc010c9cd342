"""The ``moving`` set: its draw, the goal filter, the re-targeted segment and a reach whose cube moves."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.tasks import perturbations
from drake_dmp.tasks.demonstrator import segments_of
from drake_dmp.tasks.geometry import Rect, SceneGeometry
from drake_dmp.tasks.moving import GOAL_TIME_CONSTANT, goal_filter
from drake_dmp.tasks.operator import drive
from drake_dmp.tasks.scene import scene_geometry
from drake_dmp.tasks.sequence import plan_sequence
from drake_dmp.tasks.specs import Tool, task_cubes, task_waypoints

GEOM = SceneGeometry(table_top_z=0.78, table=Rect((0.75, 0.0), (0.3, 0.6)), cube_size=(0.045, 0.028, 0.045),
                     cubes_xy=((0.65, 0.1), (0.65, -0.1)), target=Rect((0.8, -0.35), (0.075, 0.075)))


@pytest.mark.parametrize("task", ["reach", "push-one", "pick-place"])
def test_moving_draw_is_seeded_bounded_and_keeps_the_scene_feasible(task):
    moved = task_cubes(task, GEOM)
    for seed in range(12):
        a = perturbations.draw("moving", task, seed, GEOM)
        assert a == perturbations.draw("moving", task, seed, GEOM) and a.set == "moving"
        fraction, dx, dy = a.move
        lo, hi = perturbations.MOVE_WINDOW[task]
        assert lo <= fraction <= hi
        assert perturbations.MOVE_DISTANCE[0] - 1e-12 <= np.hypot(dx, dy) <= perturbations.MOVE_DISTANCE[1] + 1e-12
        assert not a.moves_scene and not any(a.start_offset)  # the scene starts as demonstrated
        others = [np.array(xy) for i, xy in enumerate(GEOM.cubes_xy) if i not in moved]
        if task == "reach":
            xy = np.add(GEOM.cubes_xy[moved[0]], (dx, dy))
            assert perturbations.workspace(GEOM).contains(xy)
            assert all(np.linalg.norm(xy - o) >= perturbations.CUBE_CLEARANCE for o in others)
        else:
            after = GEOM.with_target(np.add(GEOM.target.center_xy, (dx, dy)))
            assert GEOM.table.contains(after.target.center_xy, margin=after.target.half_xy[0])
            assert all(not after.target.contains(o, margin=-0.03) for o in others)
            assert perturbations.same_plan(task, GEOM, after, Tool())
    assert len({perturbations.draw("moving", task, s, GEOM).move for s in range(12)}) == 12


def test_same_plan_refuses_a_push_from_the_other_side():
    k = task_cubes("push-one", GEOM)[0]
    beyond = GEOM.with_target((GEOM.cubes_xy[k][0] - 0.12, GEOM.target.center_xy[1]))  # behind the cube in x
    assert perturbations.same_plan("push-one", GEOM, GEOM.with_target((0.78, -0.33)), Tool())
    assert not perturbations.same_plan("push-one", GEOM, beyond, Tool())


@pytest.mark.parametrize("time_step", [None, 0.005])
def test_goal_filter_is_first_order_from_the_initial_goal(time_step):
    g0, g1 = np.array([0.6, -0.1, 0.9]), np.array([0.7, -0.05, 0.9])
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(g1))
    filt = builder.AddSystem(goal_filter(g0, time_step=time_step))
    builder.Connect(source.get_output_port(), filt.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.Initialize()
    context = filt.GetMyContextFromRoot(simulator.get_context())
    assert np.allclose(filt.get_output_port().Eval(context), g0)
    for t in (0.2, 0.5, 1.5):
        simulator.AdvanceTo(t)
        expected = g1 + (g0 - g1) * np.exp(-t / GOAL_TIME_CONSTANT)
        assert np.allclose(filt.get_output_port().Eval(context), expected, atol=1e-4)


@pytest.fixture(scope="module")
def pick_place_plan():
    """pick-place on GEOM from the operator's signal (no simulation), and its segments."""
    tool = Tool()
    waypoints = task_waypoints("pick-place", GEOM, tool)
    p0, R0 = np.array([0.6, -0.3, 1.05]), np.asarray(waypoints[0].R)
    signal = drive(p0, R0, waypoints, seed=0)
    demo = Demonstration(signal.t, positions=signal.p, orientations=signal.R, name="pick-place")
    X0 = RigidTransform(RotationMatrix(R0), p0)
    return demo, segments_of(signal, waypoints), tool, X0


def test_a_target_moved_mid_carry_re_targets_the_segment_under_way(pick_place_plan):
    demo, segments, tool, X0 = pick_place_plan
    static = plan_sequence("pick-place", demo, segments, GEOM, tool, X0)
    after = GEOM.with_target(np.add(GEOM.target.center_xy, (-0.06, 0.05)))
    # a move after the end changes nothing: the nominal plan is the static one
    late = plan_sequence("pick-place", demo, segments, GEOM, tool, X0, moved=(static[0][-1] + 1.0, after))
    assert all(np.array_equal(a, b) for a, b in zip(static[:3], late[:3]))
    carry = next(s for s in segments if s.label == "carry")
    start = segments[[s.label for s in segments].index("carry") - 1].t_end - demo.t[0]
    t_move = start + 0.3 * (carry.t_end - demo.t[0] - start)
    t, p, R, grip = plan_sequence("pick-place", demo, segments, GEOM, tool, X0, moved=(t_move, after))
    before = t < t_move - 1e-9
    assert np.array_equal(t, static[0]) and np.allclose(p[before], static[1][before])
    assert np.all(np.isfinite(p)) and np.allclose(np.einsum("tij,tkj->tik", R, R), np.eye(3), atol=1e-6)
    place = task_waypoints("pick-place", after, tool)
    k_carry = int(np.searchsorted(t, carry.t_end - demo.t[0]))
    # the carry ends over the moved target (goal filter settled), the motion continues from there
    assert np.linalg.norm(p[k_carry, :2] - np.array(place[3].p[:2])) < 0.01
    assert np.linalg.norm(p[-1] - np.array(place[-1].p)) < 0.005
    assert np.max(np.linalg.norm(np.diff(p, axis=0), axis=1)) < 0.03  # no jump at the move
    assert np.array_equal(grip[0], static[3][0])


@pytest.fixture(scope="module")
def reach_moving():
    """The reach demonstration on the default scene, its model and a moving-set case."""
    from drake_dmp.station.scenario import load_scenario
    from drake_dmp.tasks.demonstrator import record
    from drake_dmp.tasks.execution import learn

    scenario = load_scenario("default")
    rec = record("reach", scenario, seed=0)
    pert = perturbations.draw("moving", "reach", 0, scene_geometry(scenario))
    return scenario, rec, learn(rec.demo, "reach"), pert


@pytest.mark.parametrize("follow", [True, False])
def test_reach_follows_a_cube_moved_during_the_run(reach_moving, follow):
    """Full contact simulation: the cube is moved mid-reach; with the goal following it the reach
    ends grasp-ready at the moved cube, with the static goal it ends where the cube was."""
    from drake_dmp.tasks.execution import execute

    scenario, rec, model, pert = reach_moving
    out = execute("reach", scenario, model, rec.demo, pert, follow_goal=follow)
    geometry = scene_geometry(scenario)
    cube = out.log.cubes[geometry.cube_names[task_cubes("reach", geometry)[0]]].positions
    t_move = pert.move[0] * rec.demo.duration
    assert np.linalg.norm(cube[-1, :2] - cube[0, :2] - pert.move[1:]) < 0.005  # the cube was moved
    assert np.linalg.norm(cube[out.log.t < t_move - 0.05][-1] - cube[0]) < 1e-3  # ... at t_move
    assert out.success == follow, (out.reason, out.reach)
    if follow:
        assert out.reach.position_error < 0.005 and not out.bad_contacts
        assert out.diagram.GetSubsystemByName("goal_filter").get_input_port().size() == 3
    else:
        assert out.reach.position_error == pytest.approx(np.hypot(*pert.move[1:]), abs=0.01)


def test_a_moving_case_is_described_by_what_moves_when():
    from drake_dmp.reports.views import describe_perturbation

    pert = perturbations.Perturbation("moving", 0, move=(0.3, 0.05, -0.02), notes={"moves": "target"})
    assert describe_perturbation(pert) == "perturbation moving: target moved by (+5.0, -2.0) cm at 30 % of the motion"
