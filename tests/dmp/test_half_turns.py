"""Demonstrated turns near and beyond a half turn.

The quaternion DMP (Ude et al. 2014) works on S^3: learned against the continuous goal
quaternion, its error may exceed pi, so it reproduces turns of more than 180 deg.  The matrix DMP's
``log(R_g R^T)`` wraps at pi (inherent to 2.14): it warns, and names the quaternion kind.
"""

import logging

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import so3
from drake_dmp.dmp.learn import fit
from drake_dmp.dmp.model import DmpModel, load
from drake_dmp.errors import ModelFileError

AXIS = np.array([0.0, 0.6, 0.8])


def turn_demo(degrees: float, samples: int = 200) -> Demonstration:
    """A minimum-jerk turn of ``degrees`` about a fixed axis, from a tilted start, over 2 s."""
    t = np.linspace(0.0, 2.0, samples)
    s = t / 2.0
    angle = np.radians(degrees) * (10 * s**3 - 15 * s**4 + 6 * s**5)
    r0 = Rotation.from_euler("ZYX", [0.3, -0.2, 0.5]).as_matrix()
    return Demonstration(t, None, Rotation.from_rotvec(angle[:, None] * AXIS).as_matrix() @ r0)


def angle_deg(a, b) -> np.ndarray:
    return np.degrees(np.linalg.norm(so3.rotation_error(a, b), axis=-1))


@pytest.mark.parametrize("degrees", [179.9, 181.0, 200.0, 300.0])
def test_quaternion_dmp_reproduces_turns_beyond_a_half_turn(degrees, tmp_path):
    demo = turn_demo(degrees)
    model = fit(demo, orientation="quaternion")
    turn = np.linalg.norm(model.orientation.displacement())
    assert np.degrees(turn) == pytest.approx(degrees, abs=1e-6)  # the continuous turn, not its complement
    back = load(model.save(tmp_path / "m.json"))  # the way round survives the file
    for m, method in ((model, "etd"), (model, "rk4"), (model, "thesis"), (model, "rk"), (back, "etd")):
        traj = m.rollout(method=method)
        err = angle_deg(traj.orientations, demo.orientations)
        assert err.max() < 5.0, (method, err.max())
        assert err[-1] < 0.1, (method, err[-1])
    assert np.abs(model.orientation.weights).max() < 5e3  # no fight against a wrong-way error


def test_new_goal_near_a_long_demonstrated_turn_is_reached_the_same_way_round():
    model = fit(turn_demo(300.0), orientation="quaternion")
    r0 = model.orientation.start
    for degrees in (280.0, 320.0):
        goal = Rotation.from_rotvec(np.radians(degrees) * AXIS).as_matrix() @ r0
        traj = model.rollout(goal_orientation=goal)
        assert angle_deg(goal, traj.orientations[-1]) < 0.1
        q = traj.quaternions  # continuous: its total turn is the angle actually travelled
        travelled = np.linalg.norm(so3.quat_error(q[-1], q[0]))
        assert np.degrees(travelled) == pytest.approx(degrees, abs=0.5)


def test_short_demonstrations_keep_the_shortest_way_to_any_goal():
    """Below a half turn nothing changed: a new goal is reached the short way (as by the matrix DMP)."""
    model = fit(turn_demo(90.0), orientation="quaternion")
    r0 = model.orientation.start
    goal = Rotation.from_rotvec(np.radians(-100.0) * AXIS).as_matrix() @ r0
    assert np.degrees(np.linalg.norm(model.orientation.displacement(r0, goal))) == pytest.approx(100.0)


def test_a_goal_quaternion_that_is_not_the_goal_is_a_file_error():
    data = fit(turn_demo(200.0), orientation="quaternion").to_dict()
    data["orientation"]["goal_quaternion"] = [1.0, 0.0, 0.0, 0.0]
    with pytest.raises(ModelFileError, match=r"orientation\.goal_quaternion"):
        DmpModel.from_dict(data)


def test_model_files_without_goal_quaternion_still_load():
    model = fit(turn_demo(120.0), orientation="quaternion")
    data = model.to_dict()
    del data["orientation"]["goal_quaternion"]
    old = DmpModel.from_dict(data)
    assert old.orientation.goal_quaternion is None
    np.testing.assert_allclose(old.rollout().orientations, model.rollout().orientations, atol=1e-12)
@pytest.mark.parametrize("degrees", [176.0, 179.6, 180.0, 180.5, 200.0, 300.0])
def test_matrix_dmp_warns_near_and_beyond_a_half_turn(degrees, caplog):
    demo = turn_demo(degrees, samples=100)
    with caplog.at_level(logging.WARNING, logger="drake_dmp.dmp.learn"):
        fit(demo, orientation="matrix")
    assert any("orientation='quaternion'" in r.getMessage() and "demos[0].orientations" in r.getMessage()
               for r in caplog.records), caplog.text
    traj = fit(demo, orientation="quaternion").rollout()
    assert angle_deg(traj.orientations, demo.orientations).max() < 5.0


def test_matrix_dmp_is_quiet_on_ordinary_turns(caplog):
    with caplog.at_level(logging.WARNING, logger="drake_dmp.dmp.learn"):
        model = fit(turn_demo(150.0, samples=100), orientation="matrix", rotation_basis=30)
    assert not caplog.records
    assert angle_deg(model.rollout().orientations, turn_demo(150.0, samples=100).orientations).max() < 5.0
