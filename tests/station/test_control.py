"""Diff IK: tracks a moving target, respects joint limits on an unreachable one and reports it."""

import logging
import sys
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform

from drake_dmp.station import load_scenario
from drake_dmp.station.harness import StationHarness

sys.path.insert(0, str(Path(__file__).resolve().parent))
import station_experiments as checks

#: The default scene started in the neutral pose (the shipped scenes start in ``ready``), for the
#: tests written around the neutral pose's arm shape.
NEUTRAL = "baxter: {initial_pose: neutral}"


def test_diff_ik_tracks_a_moving_target_within_2_mm():
    r = checks.tracking(load_scenario("default", overrides=NEUTRAL), duration=4.0, settle=1.5)   # 5 cm circle at 7.9 cm/s
    assert r.max_error_mm < 2.0
    assert not r.flagged and not r.blocked
    assert r.right_arm_drift_mm < 1.0   # the other arm was held still
    assert r.head_drift_rad < 1e-3      # and the head


def test_unreachable_target_stays_within_limits_and_is_reported(caplog):
    run = StationHarness.make(load_scenario("default", overrides=NEUTRAL))
    X0 = run.station.initial_endpoint_pose("left")
    far = RigidTransform(X0.rotation(), [1.6, 0.9, 1.0])  # 1.5 m from the shoulder
    run.fix("baxter.left.X_WE_desired", far)
    with caplog.at_level(logging.WARNING, logger="drake_dmp.station.controllers"):
        run.advance(3.0)
    status = run.out("baxter.left.ik_status")
    assert status[0] == 1.0 and status[1] > 0.3
    assert any("unreachable" in r.getMessage() for r in caplog.records)
    plant = run.station.controller_plant
    lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    q = run.out("baxter.state")[: plant.num_positions()]
    q_cmd = run.out("baxter.left.q_command")
    assert np.all(q_cmd >= lower - 1e-9) and np.all(q_cmd <= upper + 1e-9)
    assert np.all(q >= lower - 0.01) and np.all(q <= upper + 0.01)
    # back to a reachable target: the flag clears
    run.fix("baxter.left.X_WE_desired", X0)
    run.advance(6.0)
    assert run.out("baxter.left.ik_status")[0] == 0.0


def test_long_feasible_move_is_not_flagged():
    """A 25 cm jump across the table: velocity-limited, takes a while, but makes progress."""
    run = StationHarness.make("default")
    X0 = run.station.initial_endpoint_pose("left")
    target = RigidTransform(X0.rotation(), X0.translation() + [0.0, -0.25, -0.05])
    run.fix("baxter.left.X_WE_desired", target)
    flagged, t = False, 0.0
    while t < 3.0 - 1e-9:
        t += 0.1
        run.advance(t)
        flagged |= bool(run.out("baxter.left.ik_status")[0])
    assert not flagged
    assert np.linalg.norm(run.out("baxter.left.X_WE").translation() - target.translation()) < 2e-3


def test_shipped_cubes_and_targets_are_reachable_with_the_gripper_down():
    from drake_dmp.errors import UnreachableGoalError
    from drake_dmp.station.harness import R_WE_DOWN
    from drake_dmp.station.ik import solve_arm_ik

    for name in ("default", "one_cube"):
        s = load_scenario(name)
        probe = StationHarness.make(s)
        points = [(c.xy[0], c.xy[1], s.cube_center_z(c)) for c in s.cubes]
        points.append((*s.target_area.xy, s.table.height + 0.1))
        for p in points:  # by the arm on the same side, or by either arm for points in the middle
            sides = ("left", "right") if abs(p[1]) < 0.2 else (("left",) if p[1] > 0 else ("right",))
            reached = []
            for side in sides:
                try:
                    reached.append(solve_arm_ik(probe.station, side, RigidTransform(R_WE_DOWN, list(p))).shape)
                except UnreachableGoalError:
                    pass
            assert (7,) in reached, (name, p)


def test_unreachable_ik_goal_is_a_typed_error():
    import pytest

    from drake_dmp.errors import UnreachableGoalError
    from drake_dmp.station.harness import R_WE_DOWN
    from drake_dmp.station.ik import solve_arm_ik

    probe = StationHarness.make("one_cube")
    with pytest.raises(UnreachableGoalError, match="X_WE="):
        solve_arm_ik(probe.station, "left", RigidTransform(R_WE_DOWN, [1.8, 0.0, 0.8]))


def test_gripper_squeeze_is_force_limited():

    s = load_scenario("one_cube", overrides=NEUTRAL)
    s.control.gripper_force_limit = 4.0   # the PD (2000 N/m x 6 mm) asks for more: saturates
    for force in checks.grip_forces(s):
        assert 0.8 * 4.0 < force < 1.05 * 4.0


def test_joint_centering_moves_the_elbow_in_the_null_space_only():

    s = load_scenario("default", overrides=NEUTRAL)
    s.control.joint_centering_gain = 2.0
    s.control.left_posture = [0.0, -0.55, 0.4, 0.75, 0.0, 1.26, 0.0]   # neutral with e0 turned 0.4 rad
    run = StationHarness.make(s)
    X0 = run.station.initial_endpoint_pose("left")
    run.fix("baxter.left.X_WE_desired", X0)
    run.advance(3.0)
    e0 = run.station.controller_baxter.joint("left_e0").position_start()
    assert run.out("baxter.state")[e0] > 0.1                            # the elbow turned towards 0.4
    assert np.linalg.norm(run.out("baxter.left.X_WE").translation() - X0.translation()) < 2e-3


def test_stuck_creeping_command_is_flagged_within_half_a_second_of_stalling():
    """40 cm below neutral: the command creeps near the joint limits (Drake: "stuck" at ~1.04 s)."""
    from drake_dmp.station.monitor import IK_STATUS_FIELDS

    run = StationHarness.make(load_scenario("default", overrides=NEUTRAL))
    X0 = run.station.initial_endpoint_pose("left")
    run.fix("baxter.left.X_WE_desired", RigidTransform(X0.rotation(), X0.translation() + [0, 0, -0.40]))
    run.advance(1.0)
    assert run.out("baxter.left.ik_status")[0] == 0.0     # still making progress
    run.advance(1.5)
    status = dict(zip(IK_STATUS_FIELDS, run.out("baxter.left.ik_status")))
    assert status["unreachable"] == 1.0 and status["position_error"] > 0.1
    assert status["diff_ik_status"] == 2.0                 # Drake's kStuck
    assert status["blocked"] == 0.0                        # the arm follows its command
    assert abs(status["measured_position_error"] - status["position_error"]) < 0.005


def test_arm_pressed_on_the_table_is_reported_blocked():
    """Gripper down over the table, commanded 6 cm into it: the command converges, the arm cannot."""
    from drake_dmp.station.harness import R_WE_DOWN
    from drake_dmp.station.ik import solve_arm_ik
    from drake_dmp.station.monitor import IK_STATUS_FIELDS

    s = load_scenario("one_cube")
    p = np.array([0.6, 0.35, s.table.height + 0.03])
    q = solve_arm_ik(StationHarness.make(s).station, "left", RigidTransform(R_WE_DOWN, p))
    run = StationHarness.make(s, arm_q={"left": q})
    run.fix("baxter.left.X_WE_desired", RigidTransform(R_WE_DOWN, p - [0, 0, 0.06]))
    run.advance(1.0)
    status = dict(zip(IK_STATUS_FIELDS, run.out("baxter.left.ik_status")))
    assert status["unreachable"] == 0.0 and status["position_error"] < 0.005
    assert status["blocked"] == 1.0 and status["measured_position_error"] > 0.03
    assert status["velocity_ratio"] < 1.0


def test_monitor_at_a_lower_rate_flags_the_unreachable_target():
    """``add_station(monitor_period=...)``: the monitor updates every 5th diff-IK period and still
    flags a target out of reach (its timers count its own period)."""
    from pydrake.systems.framework import DiagramBuilder

    from drake_dmp.station import load_scenario
    from drake_dmp.station.builder import add_station, make_simulator

    scenario = load_scenario("default")
    builder = DiagramBuilder()
    st = add_station(builder, scenario, monitor_period=5 * scenario.control.diff_ik_period)
    diagram = builder.Build()
    monitor = st.systems["baxter.left.reachability"]
    simulator = make_simulator(diagram, scenario)
    context = simulator.get_mutable_context()
    st.set_initial_conditions(context)
    X0 = st.initial_endpoint_pose("left")
    hold = st.systems["baxter.left.pose_hold"]
    hold.get_input_port().FixValue(hold.GetMyMutableContextFromRoot(context),
                                   RigidTransform(X0.rotation(), [1.6, 0.9, 1.0]))
    simulator.AdvanceTo(2.0)
    status = monitor.GetOutputPort("ik_status").Eval(monitor.GetMyContextFromRoot(context))
    assert status[0] == 1.0 and status[1] > 0.3
    assert monitor.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == 5 * scenario.control.diff_ik_period
