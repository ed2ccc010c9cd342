"""The PoseTrajectory type: derived forms of the orientations, rates, other time grids."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations import Demonstration
from drake_dmp.dmp import derivatives
from drake_dmp.dmp.trajectory import PoseTrajectory
from drake_dmp.errors import ParameterError

T = np.linspace(0.0, 2.0, 41)


def _path(seed: int, n: int = 30) -> np.ndarray:
    """A smooth random rotation path (``n`` samples), crossing w = 0 for large rates."""
    rng = np.random.default_rng(seed)
    rates = rng.normal(0.0, 2.0, 3)
    turn = Rotation.from_rotvec(np.linspace(0, 1, n)[:, None] * rates)
    return (turn * Rotation.random(random_state=seed)).as_matrix()


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_quaternions_and_euler_angles_give_back_the_orientations(seed):
    r = _path(seed)
    traj = PoseTrajectory(np.linspace(0.0, 1.0, len(r)), orientations=r)
    q, e = traj.quaternions, traj.euler_zyx
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) >= 0.0)          # continuous signs
    assert np.all(np.abs(np.diff(e, axis=0)) < np.pi)                     # unwrapped
    back = PoseTrajectory.from_quaternions(traj.t, quaternions=q)
    np.testing.assert_allclose(back.orientations, r, atol=1e-12)
    np.testing.assert_allclose(PoseTrajectory.from_euler_zyx(traj.t, angles=e).orientations, r, atol=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.integers(3, 80))
def test_resampling_keeps_the_endpoints(seed, n):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.01, 0.2, 30))
    p = rng.normal(size=(30, 3)).cumsum(axis=0)
    traj = PoseTrajectory(t, p, _path(seed), name="x")
    out = traj.resampled(n)
    assert out.n_samples == n and out.name == "x" and out.position_columns == ("x", "y", "z")
    assert out.t[0] == t[0] and out.t[-1] == pytest.approx(t[-1], abs=1e-12)
    np.testing.assert_allclose(out.positions[[0, -1]], p[[0, -1]], atol=1e-9)
    np.testing.assert_allclose(out.orientations[[0, -1]], traj.orientations[[0, -1]], atol=1e-9)


def test_known_rates_are_kept_and_missing_ones_derived_with_the_learners_formula():
    p = np.column_stack([np.sin(T), T**2])
    r = Rotation.from_rotvec(0.7 * T[:, None] * [0.0, 0.0, 1.0]).as_matrix()
    derived = PoseTrajectory(T, p, r)
    v, a = derivatives.time_derivatives(T, p)
    np.testing.assert_array_equal(derived.velocities, v)
    np.testing.assert_array_equal(derived.accelerations, a)
    np.testing.assert_allclose(derived.angular_velocities, np.tile([0.0, 0.0, 0.7], (T.size, 1)), atol=1e-12)
    known = PoseTrajectory(T, p, r, velocities=np.ones_like(p))
    np.testing.assert_array_equal(known.velocities, 1.0)
    assert PoseTrajectory(T, p).angular_velocities is None
    assert PoseTrajectory(T, orientations=r).velocities is None


def test_arrays_are_read_only_and_assignments_checked():
    traj = PoseTrajectory(T, position_columns=("x", "z"))
    traj.positions = np.zeros((T.size, 2))
    with pytest.raises(ValueError):
        traj.positions[0, 0] = 1.0
    with pytest.raises(ParameterError, match="positions"):
        traj.positions = np.zeros((T.size - 1, 2))
    with pytest.raises(ParameterError, match="position_columns names 2"):
        traj.positions = np.zeros((T.size, 3))
    demo = Demonstration(T, np.zeros((T.size, 2)))
    with pytest.raises(AttributeError, match="read-only"):
        demo.positions = np.ones((T.size, 2))


def test_poses_decimation_and_subclass_kept():
    r = _path(3, T.size)
    p = np.column_stack([T, 2 * T, 3 * T])
    traj = PoseTrajectory.from_poses(T, PoseTrajectory(T, p, r).poses, name="E")
    np.testing.assert_array_equal(traj.positions, p)
    np.testing.assert_array_equal(traj.orientations, r)
    step = traj.decimated(0.2)                      # every 4th sample of a 50 ms grid
    np.testing.assert_allclose(step.t, np.arange(0.0, 2.0 + 1e-9, 0.2))
    np.testing.assert_array_equal(step.positions, p[::4])
    demo = Demonstration(T, p, r)
    assert type(demo.resampled(10)) is Demonstration and type(demo.decimated(0.2)) is Demonstration
    with pytest.raises(ParameterError, match="position_columns"):
        _ = PoseTrajectory(T, p[:, :2], r).poses
