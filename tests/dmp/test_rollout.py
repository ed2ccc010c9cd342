"""Rollout integrators against an independent high-accuracy solution (scipy solve_ivp)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import rotations, so3
from drake_dmp.dmp.derivatives import angular_velocity, time_derivatives
from drake_dmp.dmp.learn import fit
from drake_dmp.dmp.rollout import RolloutOptions


@pytest.fixture(scope="module")
def pose_model():
    p, r = thesis_demo("nonlinear", 200), thesis_demo("euler_nonlinear", 200)
    return fit(Demonstration(p.t, p.positions, orientations=r.orientations), n_basis=60, rotation_basis=60)


@pytest.mark.parametrize("preset", ["default", "thesis"])
def test_exact_translation_matches_solve_ivp(preset):
    model = fit(thesis_demo("nonlinear"), n_basis=100, preset=preset)
    kw = {"goal": [2.0, -1.0, 0.5], "options": RolloutOptions(start_velocity=[0.3, 0.0, -0.2])}
    ref, exact = model.rollout(method="rk", **kw), model.rollout(**kw)
    np.testing.assert_allclose(exact.positions, ref.positions, atol=1e-7)
    np.testing.assert_allclose(exact.velocities, ref.velocities, atol=1e-5)
    np.testing.assert_allclose(exact.accelerations, ref.accelerations, atol=1e-3 * np.abs(ref.accelerations).max())
    thesis = model.rollout(method="thesis", **kw)  # first order: close, not equal
    assert 1e-6 < np.abs(thesis.positions - ref.positions).max() < 2e-2
    v, _ = time_derivatives(exact.t, exact.positions)
    np.testing.assert_allclose(v[5:-5], exact.velocities[5:-5], atol=1e-3 * np.abs(v).max())


@pytest.mark.parametrize("method", ["etd", "rk4"])
@pytest.mark.parametrize("kind", ["matrix", "quaternion"])
def test_orientation_integrators_match_solve_ivp(pose_model, kind, method):
    model = pose_model if kind == "matrix" else fit(thesis_demo("euler_nonlinear", 200), rotation_basis=60,
                                                      orientation="quaternion")
    rg = Rotation.from_euler("ZYX", [-1.0, 0.7, 2.5]).as_matrix()
    kw = {"goal_orientation": rg, "options": RolloutOptions(start_angular_velocity=[0.5, -0.2, 0.1])}
    ref, fast = model.rollout(method="rk", **kw), model.rollout(method=method, **kw)
    np.testing.assert_allclose(fast.orientations, ref.orientations, atol=1e-6)
    np.testing.assert_allclose(fast.angular_velocities, ref.angular_velocities, atol=3e-5)
    assert rotations.orthonormality_error(fast.orientations) < 1e-9
    thesis = model.rollout(method="thesis", **kw)
    assert rotations.orthonormality_error(thesis.orientations) < 1e-9
    assert np.abs(thesis.orientations - ref.orientations).max() < 5e-2
    # omega is the world-frame rate of the rotations returned
    fine = model.rollout(samples=1000, **kw)
    w, _ = angular_velocity(fine.t, fine.orientations)
    np.testing.assert_allclose(w[5:-5], fine.angular_velocities[5:-5], atol=2e-3 * np.abs(w).max())


def test_matrix_kind_takes_the_short_way_through_pi():
    t = np.linspace(0, 1, 100)
    demo = Demonstration.from_euler_zyx(t, angles=np.stack([np.sin(t), 0 * t, 0 * t], -1))  # about z
    model = fit(demo, rotation_basis=20)
    assert model.orientation.unit_axes.tolist() == [True, True, False]
    rg = Rotation.from_rotvec([0.0, 0.0, np.pi - 1e-3]).as_matrix() @ model.orientation.start  # nearly a half turn away
    for method in ("etd", "rk4", "rk", "thesis"):
        traj = model.rollout(goal_orientation=rg, method=method, samples=400)
        assert np.linalg.norm(so3.rotation_error(rg, traj.orientations[-1])) < 0.05
        assert rotations.orthonormality_error(traj.orientations) < 1e-9


def test_axes_kind_outputs_consistent_rates():
    demo = thesis_demo("euler_nonlinear", 200)
    model = fit(demo, rotation_basis=(40, 60, 80), orientation="axes")
    assert [a.basis.size for a in model.orientation.axes] == [40, 60, 80]
    traj = model.rollout(goal_orientation=Rotation.from_euler("ZYX", [0.5, -0.3, 0.8]).as_matrix(), samples=1000)
    w, _ = angular_velocity(traj.t, traj.orientations)  # finite differences: coarse where omega jumps
    np.testing.assert_allclose(w[5:-5], traj.angular_velocities[5:-5], atol=2e-3 * np.abs(w).max())
    q = traj.quaternions
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)


def test_pose_rollout_has_every_output(pose_model):
    traj = pose_model.rollout(samples=77, duration=3.0)
    assert traj.t[0] == 0.0 and traj.t[-1] == 3.0 and len(traj.t) == 77
    assert traj.positions.shape == traj.velocities.shape == traj.accelerations.shape == (77, 3)
    assert traj.orientations.shape == (77, 3, 3) and traj.angular_velocities.shape == (77, 3)
    assert traj.quaternions.shape == (77, 4) and traj.euler_zyx.shape == (77, 3)
    assert traj.position_columns == ("x", "y", "z")
    np.testing.assert_allclose(traj.velocities[0], 0.0)
    np.testing.assert_allclose(traj.angular_velocities[0], 0.0)
