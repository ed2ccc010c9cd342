"""The start-pose IK on the corners of the thesis's start perturbations (3.2.3) from the shipped
scenes' initial pose: +-50 % of the cube size on each axis, +-30 deg in roll and pitch (the angles
the push demonstrations barely change) and +-5 deg in yaw.  A start is reached from the initial
configuration by a continuous motion, or reported unreachable; only tilting the tool forward and
outward by 30 deg in both (the wrist pushed into the shoulder, the elbow at its limit) loses the arm."""

import itertools

import numpy as np
import pytest

from drake_dmp.errors import UnreachableGoalError
from drake_dmp.station.facts import arm_position_limits
from drake_dmp.station.ik import approach_arm_ik, arm_ik_guesses
from drake_dmp.station.scenario import load_scenario
from drake_dmp.tasks.execution import offset_pose, start_configuration
from drake_dmp.tasks.rig import build_rig
from drake_dmp.tasks.scene import scene_geometry

#: A start of the ``start30`` set (seed 2 of the default scene): roll -20 deg, pitch -26 deg.
FOLDED_ONLY = (-0.0067, 0.0002, 0.0017, -0.3459, -0.4540, 0.0151)


@pytest.mark.parametrize("scenario, side, outward_roll", [("default", "right", -1.0), ("one_cube", "left", 1.0)])
def test_every_corner_of_the_wide_start_box_is_reached_unless_tipped_forward_and_outward(scenario, side,
                                                                                          outward_roll):
    s = load_scenario(scenario)
    probe = build_rig(s, side)
    half = np.concatenate([0.5 * np.asarray(scene_geometry(s).cube_size), np.radians([30.0, 30.0, 5.0])])
    lower, upper = arm_position_limits(side)
    missed = 0
    for signs in itertools.product((-1.0, 1.0), repeat=6):
        offset = np.array(signs) * half
        try:
            q = start_configuration(probe, offset)
        except UnreachableGoalError:
            assert signs[3:5] == (outward_roll, -1.0), signs
            missed += 1
            continue
        assert np.all(q >= lower - 1e-6) and np.all(q <= upper + 1e-6)
        X = probe.endpoint_pose(q)
        X_want = offset_pose(probe.endpoint_pose(), offset)
        assert np.linalg.norm(X.translation() - X_want.translation()) < 2e-4, signs
        assert X.rotation().inverse().multiply(X_want.rotation()).ToAngleAxis().angle() < 2e-3, signs
    assert missed <= 16


def test_a_start_only_a_folded_configuration_reaches_is_reported_unreachable():
    probe = build_rig(load_scenario("default"), "right")
    X = offset_pose(probe.endpoint_pose(), FOLDED_ONLY)
    q = probe.solve_ik(X, guesses=arm_ik_guesses(probe.station, "right"))
    assert q[1] < -1.8 and q[3] > 2.5  # the shoulder raised past vertical, the elbow folded to its limit
    with pytest.raises(UnreachableGoalError, match="of the way"):
        start_configuration(probe, FOLDED_ONLY)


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
