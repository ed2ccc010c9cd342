"""Start/goal/time changes as in thesis figures 3.7-3.9 and 3.13-3.15."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import rotations, so3
from drake_dmp.dmp.learn import fit
from drake_dmp.dmp.rollout import RolloutOptions


@pytest.fixture(scope="module")
def nonlinear():
    return fit(thesis_demo("nonlinear"), n_basis=100)


@pytest.fixture(scope="module")
def euler_nonlinear():
    return fit(thesis_demo("euler_nonlinear"), rotation_basis=100)


@pytest.mark.parametrize("samples", [200, 1000])
def test_fig_3_7_time_scaled_rollout_is_the_original_resampled(nonlinear, samples):
    base = nonlinear.rollout()
    # same motion over twice the time: y'(t) = y(t / 2)
    slow = nonlinear.rollout(duration=2 * nonlinear.duration, samples=samples)
    for j in range(3):
        np.testing.assert_allclose(slow.positions[:, j], np.interp(slow.t / 2, base.t, base.positions[:, j]),
                                   atol=2e-5)
    # the end velocity to 1e-6: with 200 samples over 2 s the rollout's hold of the forcing over 10 ms
    # steps alone errs by ~3e-6 m/s (global regression's weights, measured); substeps remove that
    fine = nonlinear.rollout(duration=2 * nonlinear.duration, samples=samples, options=RolloutOptions(substeps=8))
    np.testing.assert_allclose(fine.velocities[-1], base.velocities[-1] / 2, atol=1e-6)
    same_n = nonlinear.rollout(duration=2 * nonlinear.duration)
    np.testing.assert_allclose(same_n.positions, base.positions, atol=1e-10)


@pytest.mark.parametrize("goal", [(1.0, 1.0, 1.0), (-1.0, -1.0, -1.0), (2.0, 2.0, 2.0)])
def test_fig_3_8_3_9_new_start_and_goal_keep_the_shape(nonlinear, goal):
    base = nonlinear.rollout()
    p = nonlinear.translation
    start, goal = np.zeros(3), np.array(goal)
    traj = nonlinear.rollout(start=start, goal=goal, samples=300 if goal[0] == 2 else None)
    assert np.abs(traj.positions[-1] - goal).max() < 1e-2 * np.abs(goal).max()
    # per-axis scaling is an affine map of each axis (the system is linear in (y0, g, F))
    expected = start + (base.positions - p.start) * (goal - start) / (p.goal - p.start)
    if len(traj.t) == len(base.t):
        np.testing.assert_allclose(traj.positions, expected, atol=1e-9)


def test_fig_3_13_orientation_scaled_in_time(euler_nonlinear):
    base = euler_nonlinear.rollout()
    for samples in (100, 1000):
        traj = euler_nonlinear.rollout(samples=samples)
        e_base, e = base.euler_zyx, traj.euler_zyx
        for j in range(3):
            np.testing.assert_allclose(e[:, j], np.interp(traj.t, base.t, e_base[:, j]), atol=2e-3)
        assert rotations.orthonormality_error(traj.orientations) < 1e-9


@pytest.mark.parametrize("goal", [(1.0, 1.0, 1.0), (-1.0, -1.0, -1.0)])
def test_fig_3_14_3_15_orientation_new_start_and_goal(euler_nonlinear, goal):
    rg = Rotation.from_euler("ZYX", goal).as_matrix()
    traj = euler_nonlinear.rollout(start_orientation=np.eye(3), goal_orientation=rg, samples=500)
    assert np.degrees(np.linalg.norm(so3.rotation_error(rg, traj.orientations[-1]))) < 1.0
    np.testing.assert_allclose(traj.orientations[0], np.eye(3), atol=1e-12)
    # quaternion input gives the same rollout
    q = rotations.matrix_to_quat(rg)
    again = euler_nonlinear.rollout(start_orientation=[1, 0, 0, 0], goal_orientation=q, samples=500)
    np.testing.assert_allclose(again.orientations, traj.orientations, atol=1e-10)
    assert rotations.orthonormality_error(traj.orientations) < 1e-9


@pytest.mark.parametrize("duration, n", [(2.0, 200), (60.0, 1200)])
def test_short_and_long_demos_converge_by_the_end(duration, n):
    t = np.linspace(0, duration, n)
    s = t / duration
    s = s * s * (3 - 2 * s)  # a demonstration that starts and ends at rest
    pos = np.stack([np.sin(3 * s) + s, s**2, 0.3 * np.cos(2 * s)], -1)
    angles = np.stack([0.8 * s, 0.4 * np.sin(2 * s), -0.5 * s**2], -1)
    demo = Demonstration.from_euler_zyx(t, positions=pos, angles=angles)
    model = fit(demo, n_basis=60, rotation_basis=60)
    goal = pos[-1] + [0.2, -0.1, 0.3]
    rg = Rotation.from_euler("ZYX", angles[-1] + 0.2).as_matrix()
    traj = model.rollout(goal=goal, goal_orientation=rg)
    assert np.abs(traj.positions[-1] - goal).max() < 1e-2
    mean_speed = np.abs(goal - pos[0]).max() / duration
    assert np.abs(traj.velocities[-1]).max() < 0.1 * mean_speed  # at rest, relative to the motion
    assert np.linalg.norm(so3.rotation_error(rg, traj.orientations[-1])) < 1e-2
    err = np.abs(model.rollout().positions - pos).max()
    assert err < 0.05 * np.ptp(pos, axis=0).max()


@pytest.mark.parametrize("scaling", ["goal_shift", "rotodilation"])
@pytest.mark.parametrize("kind", ["matrix", "quaternion", "axes"])
def test_orientation_scalings_reach_new_goals(scaling, kind):
    demo = thesis_demo("euler_nonlinear")
    model = fit(demo, rotation_basis=50, orientation=kind, scaling=scaling)
    same = model.rollout()
    err = np.linalg.norm(so3.rotation_error(same.orientations, demo.orientations), axis=-1)
    assert np.degrees(err.max()) < 2.0  # the demonstrated movement is reproduced by every scaling
    rg = Rotation.from_euler("ZYX", [0.2, -0.4, 0.9]).as_matrix()
    traj = model.rollout(start_orientation=np.eye(3), goal_orientation=rg)
    assert np.degrees(np.linalg.norm(so3.rotation_error(rg, traj.orientations[-1]))) < 1.0
    assert rotations.orthonormality_error(traj.orientations) < 1e-9
