"""The start-pose IK on the corners of the thesis's start perturbations (3.2.3) from the shipped
scenes' initial pose: +-50 % of the cube size on each axis, +-30 deg in roll and pitch (the angles
the push demonstrations barely change) and +-5 deg in yaw.  A start is reached from the initial
configuration by a continuous motion, or reported unreachable; from the ``ready`` pose every
corner is reached, and a tool tipped far beyond them is reached only folded at the joint limits."""

import itertools

import numpy as np
import pytest

from drake_dmp.errors import UnreachableGoalError
from drake_dmp.station.facts import arm_position_limits
from drake_dmp.station.ik import approach_arm_ik, arm_ik_guesses, connected_arm_ik
from drake_dmp.station.scenario import load_scenario
from drake_dmp.tasks.execution import offset_pose, start_configuration
from drake_dmp.tasks.rig import build_rig
from drake_dmp.tasks.scene import scene_geometry

#: A right-arm configuration with the endpoint pointing down 22 cm above the table at (0.47, -0.47),
#: nearer the shoulder than ``ready``; from it, tipping the tool by roll -20 deg and pitch -26 deg
#: pushes the wrist into the shoulder.
NEAR_SHOULDER = (-0.514, -1.088, 1.075, 2.117, -0.570, 0.867, 0.901)
FOLDED_ONLY = (-0.0067, 0.0002, 0.0017, -0.3459, -0.4540, 0.0151)


@pytest.mark.parametrize("scenario, side", [("default", "right"), ("one_cube", "left")])
def test_every_corner_of_the_wide_start_box_is_reached(scenario, side):
    s = load_scenario(scenario)
    probe = build_rig(s, side)
    half = np.concatenate([0.5 * np.asarray(scene_geometry(s).cube_size), np.radians([30.0, 30.0, 5.0])])
    lower, upper = arm_position_limits(side)
    for signs in itertools.product((-1.0, 1.0), repeat=6):
        offset = np.array(signs) * half
        q = start_configuration(probe, offset)
        assert np.all(q >= lower - 1e-6) and np.all(q <= upper + 1e-6)
        X = probe.endpoint_pose(q)
        X_want = offset_pose(probe.endpoint_pose(), offset)
        assert np.linalg.norm(X.translation() - X_want.translation()) < 2e-4, signs
        assert X.rotation().inverse().multiply(X_want.rotation()).ToAngleAxis().angle() < 2e-3, signs


def test_a_start_only_a_folded_configuration_reaches_is_reported_unreachable():
    probe = build_rig(load_scenario("default"), "right")
    q0 = probe.arm_q(NEAR_SHOULDER)
    X = offset_pose(probe.station.initial_endpoint_pose("right", q0), FOLDED_ONLY)
    guesses = arm_ik_guesses(probe.station, "right")
    q = probe.solve_ik(X, np.array(NEAR_SHOULDER), guesses=guesses)
    assert q[1] < -1.8 and q[3] > 2.5  # the shoulder raised past vertical, the elbow folded to its limit
    with pytest.raises(UnreachableGoalError, match="of the way"):
        connected_arm_ik(probe.station, "right", X, q0, guesses=guesses)


def test_the_approach_ends_at_the_single_solves_answer_when_both_reach():
    probe = build_rig(load_scenario("default"), "right")
    X0 = probe.endpoint_pose()
    for offset in [(0.02, -0.01, 0.02, 0.08, -0.08, 0.05), (-0.02, 0.01, -0.02, 0.5, 0.5, -0.08),
                   (0.0, 0.0, 0.0, -0.3, 0.3, 0.0)]:
        X = offset_pose(X0, offset)
        q = approach_arm_ik(probe.station, "right", X)
        assert np.abs(q - probe.solve_ik(X)).max() < 1e-3, offset


def test_guesses_rescue_a_pose_the_seed_misses_and_unreachable_still_raises():
    s = load_scenario("default")
    probe = build_rig(s, "right")
    X0 = probe.endpoint_pose()
    folded = np.array([0.0, -2.0, 0.0, 2.6, 0.0, -1.5, 0.0])  # near the limits, far from the start
    X_far = offset_pose(X0, (0.0, 0.0, 0.0, 0.5, 0.5, 0.0))
    with pytest.raises(UnreachableGoalError):
        probe.solve_ik(X_far, folded)  # one local solve from there misses it
    guesses = arm_ik_guesses(probe.station, "right")
    q = probe.solve_ik(X_far, folded, guesses=guesses)
    assert np.linalg.norm(probe.endpoint_pose(q).translation() - X_far.translation()) < 2e-4
    with pytest.raises(UnreachableGoalError):
        probe.solve_ik(offset_pose(X0, (1.5, 0.0, 0.0)), guesses=guesses)
    with pytest.raises(UnreachableGoalError):
        start_configuration(probe, (1.5, 0.0, 0.0))
