"""Diff IK: tracks a moving target, respects joint limits on an unreachable one and reports it."""

import logging

import numpy as np
from pydrake.math import RigidTransform

from drake_dmp.station import checks
from drake_dmp.station.run import StationRun


def test_diff_ik_tracks_a_moving_target_within_2_mm():
    r = checks.tracking("default", duration=4.0, settle=1.5)   # 5 cm circle at 7.9 cm/s
    assert r.max_error_mm < 2.0
    assert not r.flagged
    assert r.right_arm_drift_mm < 1.0   # the other arm was held still


def test_unreachable_target_stays_within_limits_and_is_reported(caplog):
    run = StationRun.make("default")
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
