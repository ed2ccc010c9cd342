"""Turns near a full turn: typed errors and warnings, never a raw math error.

Ude's quaternion DMP integrates ``gamma' = -J_r(gamma)^-1 omega``, singular at ``|gamma| = 2 pi``;
both quaternion kinds lose the error's axis at a full turn, where ``q_g * conj(q_0) = -1``.
"""

import logging
import math
from functools import cache

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import rotations, so3
from drake_dmp.dmp.learn import fit
from drake_dmp.dmp.rollout import RolloutOptions
from drake_dmp.errors import DemonstrationError, ParameterError

AXIS = np.array([0.0, 0.6, 0.8])


def turn_demo(degrees: float, samples: int = 400) -> Demonstration:
    """A 2-s minimum-jerk turn of ``degrees`` about ``AXIS`` from a tilted start."""
    t = np.linspace(0.0, 2.0, samples)
    s = t / 2.0
    angle = np.radians(degrees) * (10 * s**3 - 15 * s**4 + 6 * s**5)
    return Demonstration(t, None, Rotation.from_rotvec(angle[:, None] * AXIS).as_matrix() @ Rotation.from_euler("ZYX", [0.3, -0.2, 0.5]).as_matrix())


@cache
def quaternion_model(degrees: float):
    return fit(turn_demo(degrees), orientation="quaternion")


def finite_or_typed(model, **kwargs):
    """The rollout's orientations, or None when it raised the typed error naming the goal."""
    try:
        traj = model.rollout(**kwargs)
    except ParameterError as exc:  # anything else (ValueError: math domain error) fails the test
        assert "goal_orientation" in str(exc) and "orientation='log_quaternion'" in str(exc), exc
        return None
    assert np.all(np.isfinite(traj.orientations)) and rotations.orthonormality_error(traj.orientations) < 1e-9
    return traj.orientations


@pytest.mark.parametrize("degrees", [355.0, 359.0, 359.99])
def test_etd_near_a_full_turn_refines_or_raises_a_typed_error(degrees):
    """Was ``ValueError: math domain error`` (tan of an extrapolated |gamma| beyond 2 pi)."""
    model = quaternion_model(degrees)
    for method in ("etd", "rk4"):
        finite_or_typed(model, method=method)
    assert finite_or_typed(quaternion_model(355.0), method="etd") is not None  # refined past the blow-up


def test_given_substeps_that_reach_a_full_turn_raise_naming_the_goal():
    with pytest.raises(ParameterError, match=r"goal_orientation=.*orientation='log_quaternion'"):
        quaternion_model(355.0).rollout(method="etd", options=RolloutOptions(substeps=1))


def test_a_goal_358_deg_away_from_a_300_deg_model():
    model = fit(turn_demo(300.0, 200), orientation="quaternion")
    goal = Rotation.from_rotvec(math.radians(358.0) * AXIS).as_matrix() @ model.orientation.start
    out = finite_or_typed(model, goal_orientation=goal)
    assert out is not None and np.degrees(np.linalg.norm(so3.rotation_error(goal, out[-1]))) < 0.1


def warnings_of(caplog, demo, kind):
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="drake_dmp.dmp.learn"):
        model = fit(demo, orientation=kind)
    return model, [r.getMessage() for r in caplog.records]


@pytest.mark.parametrize("kind", ["quaternion", "log_quaternion"])
def test_a_full_turn_demonstration_is_refused(kind):
    """Was silent: |D| -> 0 at q_g * conj(q_0) = -1 and the rollout 179 deg off the demonstration."""
    with pytest.raises(DemonstrationError, match=r"demos\[0\]\.orientations=.*full turn"):
        fit(turn_demo(360.0, 100), orientation=kind)


def test_ude_kind_warns_far_past_a_half_turn_and_log_quaternion_does_not(caplog):
    demo = turn_demo(340.0, 200)
    _, messages = warnings_of(caplog, demo, "quaternion")  # 111 deg off the demonstration
    assert any("orientation='log_quaternion'" in m and "demos[0].orientations" in m for m in messages), messages
    model, messages = warnings_of(caplog, demo, "log_quaternion")
    assert not messages
    err = np.linalg.norm(so3.rotation_error(model.rollout().orientations, demo.orientations), axis=-1)
    assert np.degrees(err.max()) < 0.1
    _, messages = warnings_of(caplog, turn_demo(300.0, 200), "quaternion")  # 0.03 deg: quiet
    assert not messages


def test_matrix_warning_recommends_ude_only_for_moderate_turns(caplog):
    _, moderate = warnings_of(caplog, turn_demo(300.0, 100), "matrix")
    assert any("orientation='quaternion'" in m and "reproduces" in m for m in moderate), moderate
    _, far = warnings_of(caplog, turn_demo(340.0, 100), "matrix")
    assert far and all("orientation='log_quaternion'" in m and "reproduces" not in m for m in far), far
