"""The start-pose IK reaches every corner of the thesis's start perturbations (3.2.3) from the
shipped scenes' initial pose: +-50 % of the cube size on each axis, +-30 deg in roll and pitch
(the angles the push demonstrations barely change) and +-5 deg in yaw."""

import itertools

import numpy as np
import pytest

from drake_dmp.errors import UnreachableGoalError
from drake_dmp.station.facts import arm_position_limits
from drake_dmp.station.ik import arm_ik_guesses
from drake_dmp.station.scenario import load_scenario
from drake_dmp.tasks.execution import offset_pose, start_configuration
from drake_dmp.tasks.rig import build_rig
from drake_dmp.tasks.scene import scene_geometry


@pytest.mark.parametrize("scenario, side", [("default", "right"), ("one_cube", "left")])
def test_every_corner_of_the_wide_start_box_is_feasible(scenario, side):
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
