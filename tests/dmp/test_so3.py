"""The rotation formulas (thesis 2.14, A.5-A.9, Ude et al. 2014) against scipy and pydrake."""

import warnings

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RollPitchYaw, RotationMatrix
from scipy.spatial.transform import Rotation

from drake_dmp.dmp import rotations, so3

unit = st.tuples(*[st.floats(-1, 1)] * 3).map(np.array).filter(lambda v: np.linalg.norm(v) > 1e-3)
unit = unit.map(lambda v: v / np.linalg.norm(v))
angle_near_pi = st.floats(np.pi - 1e-6, np.pi) | st.floats(0.0, np.pi) | st.floats(0.0, 1e-7)
quat = st.tuples(*[st.floats(-1, 1)] * 4).map(np.array).filter(lambda q: np.linalg.norm(q) > 1e-3)
omega = st.tuples(*[st.floats(-10, 10)] * 3).map(np.array)


@given(unit, angle_near_pi, unit, st.floats(0.0, np.pi))
def test_rotation_error_is_the_log_of_rg_rt(n, theta, m, phi):
    r = Rotation.from_rotvec(phi * m).as_matrix()
    rg = Rotation.from_rotvec(theta * n).as_matrix() @ r
    gamma = so3.rotation_error(rg, r)
    assert abs(np.linalg.norm(gamma) - theta) < 1e-7
    np.testing.assert_allclose(Rotation.from_rotvec(gamma).as_matrix() @ r, rg, atol=1e-9)
    if theta < np.pi - 1e-4:  # at exactly pi, gamma and -gamma are the same rotation
        np.testing.assert_allclose(gamma, theta * n, atol=1e-9)
    np.testing.assert_allclose(so3.rotation_error(rg[None], r[None])[0], gamma, atol=1e-9)


def test_euler_zyx_is_scipys_intrinsic_zyx_and_drakes_roll_pitch_yaw():
    """A.5: R = Rz(alpha) Ry(beta) Rx(gamma), the order the thesis writes it in."""
    a, b, c = 0.7, -0.4, 1.9
    rz, ry, rx = (RotationMatrix.MakeZRotation(a), RotationMatrix.MakeYRotation(b), RotationMatrix.MakeXRotation(c))
    thesis = (rz @ ry @ rx).matrix()
    np.testing.assert_allclose(Rotation.from_euler("ZYX", [a, b, c]).as_matrix(), thesis, atol=1e-15)
    np.testing.assert_allclose(RollPitchYaw(c, b, a).ToRotationMatrix().matrix(), thesis, atol=1e-15)


@given(st.lists(st.tuples(unit, angle_near_pi), min_size=2, max_size=8))
def test_rotation_error_of_a_series_is_the_one_sample_formula(turns):
    rg = np.stack([Rotation.from_rotvec(theta * n).as_matrix() for n, theta in turns])
    r = np.broadcast_to(np.eye(3), rg.shape)
    expected = np.stack([so3.rotation_error(a, b) for a, b in zip(rg, r)])
    np.testing.assert_allclose(so3.rotation_error(rg, r), expected, atol=1e-12)


@given(st.floats(-np.pi, np.pi), st.floats(-1.5707, 1.5707), st.floats(-np.pi, np.pi))
def test_matrix_to_euler_zyx_agrees_with_scipy_off_gimbal_lock(a, b, c):
    r = Rotation.from_euler("ZYX", [a, b, c]).as_matrix()
    angles = so3.matrix_to_euler_zyx(r)
    np.testing.assert_allclose(Rotation.from_euler("ZYX", angles).as_matrix(), r, atol=1e-7)
    if abs(b) < 1.5:
        # equal up to a full turn per angle (-pi and pi are one angle)
        d = angles - Rotation.from_matrix(r).as_euler("ZYX")
        np.testing.assert_allclose(rotations.wrap_angle(d), 0.0, atol=1e-9)


def test_gimbal_lock_cases_a8_a9():
    """In gimbal lock alpha = 0 (scipy sets the third angle to zero there instead)."""
    for beta in (np.pi / 2, -np.pi / 2):
        r = Rotation.from_euler("ZYX", [0.3, beta, -0.4]).as_matrix()
        a, b, c = so3.matrix_to_euler_zyx(r)
        assert a == 0.0 and b == beta
        np.testing.assert_allclose(Rotation.from_euler("ZYX", [a, b, c]).as_matrix(), r, atol=1e-12)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            np.testing.assert_allclose(Rotation.from_euler("ZYX", Rotation.from_matrix(r).as_euler("ZYX")).as_matrix(),
                                       r, atol=1e-12)


@given(quat, quat)
def test_quaternion_error_keeps_the_sign(p, q):
    u, v = p / np.linalg.norm(p), q / np.linalg.norm(q)
    turn = (Quaternion(u).multiply(Quaternion(v).inverse())).wxyz()  # Drake's product: an independent reference
    np.testing.assert_allclose(so3.relative_quaternion(u, v), turn, atol=1e-12)
    np.testing.assert_allclose(so3.relative_quaternion(u[None], v[None])[0], turn, atol=1e-12)
    err = so3.quat_error(u, q)  # q unnormalised on purpose
    np.testing.assert_allclose(so3.quat_error(u[None], q[None])[0], err, atol=1e-12)
    angle = 2.0 * np.arctan2(np.linalg.norm(turn[1:]), turn[0])  # in [0, 2 pi]: the sign decides
    assert abs(np.linalg.norm(err) - angle) < 1e-9
    np.testing.assert_allclose(Rotation.from_rotvec(err).as_matrix() @ rotations.quat_to_matrix(v),
                               rotations.quat_to_matrix(u), atol=1e-9)


@given(quat, omega)
def test_quat_rate_is_drakes_quaternion_rate(q, w):
    u = q / np.linalg.norm(q)
    n = max(np.linalg.norm(w), 1e-300)  # Drake's Quaternion holds unit quaternions: [0, w] = |w| [0, w / |w|]
    expected = 0.5 * n * Quaternion([0.0, *(w / n)]).multiply(Quaternion(u)).wxyz() if n > 1e-9 else np.zeros(4)
    np.testing.assert_allclose(so3.quat_rate(u, w), expected, atol=1e-12)


@given(quat, omega)
def test_steps_are_the_exponential_map(q, w):
    u = q / np.linalg.norm(q)
    dphi = 0.05 * w
    step = Rotation.from_rotvec(dphi).as_matrix()
    r = rotations.quat_to_matrix(u)
    np.testing.assert_allclose(so3.advance_rotation(r, dphi), step @ r, atol=1e-12)
    np.testing.assert_allclose(rotations.quat_to_matrix(so3.advance_quaternion(u, dphi)), step @ r, atol=1e-12)


@given(quat)
def test_conversions_are_scipys_with_w_first(q):
    u = q / np.linalg.norm(q)
    r = Rotation.from_quat(u, scalar_first=True).as_matrix()
    np.testing.assert_allclose(rotations.quat_to_matrix(q), r, atol=1e-12)
    np.testing.assert_allclose(rotations.quat_to_matrix(q[None])[0], r, atol=1e-12)
    back = rotations.matrix_to_quat(r)
    assert back[0] >= 0 and abs(abs(back @ u) - 1.0) < 1e-9
    # the same rotation as Drake's (q and -q are one rotation: at w = 0 the sign is a convention)
    np.testing.assert_allclose(abs(RotationMatrix(r).ToQuaternion().wxyz() @ back), 1.0, atol=1e-9)
    if back[0] > 1e-6:  # the sign convention w >= 0 is ambiguous only at w = 0
        np.testing.assert_allclose(rotations.matrix_to_quat(r[None])[0], back, atol=1e-12)


def test_quaternion_path_is_continuous_and_angles_wrap():
    q = Rotation.from_rotvec(np.outer(np.linspace(0, 6, 50), [0, 0, 1.0])).as_quat(scalar_first=True)
    r = rotations.quat_to_matrix(np.where((np.arange(50) % 3 == 0)[:, None], -q, q))
    cont = rotations.quaternion_path(r)
    assert np.all(np.sum(cont[1:] * cont[:-1], axis=1) > 0)
    np.testing.assert_allclose(rotations.euler_zyx_path(r)[:, 0], np.linspace(0, 6, 50), atol=1e-12)
    np.testing.assert_allclose(rotations.wrap_angle([3 * np.pi / 2, -3 * np.pi / 2, 0.5]),
                               [-np.pi / 2, np.pi / 2, 0.5], atol=1e-15)
    np.testing.assert_allclose(rotations.nearest_branch(0.1, 4 * np.pi), 4 * np.pi + 0.1, atol=1e-12)
    ra, rb = Rotation.from_rotvec([[0.3, 0.2, -0.1], [0.0, 2.0, 1.0]]).as_matrix()
    angle = RotationMatrix(ra).InvertAndCompose(RotationMatrix(rb)).ToAngleAxis().angle()
    assert abs(rotations.rotation_angle(ra, rb) - angle) < 1e-12
