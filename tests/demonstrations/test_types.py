"""The Demonstration type: validation at construction, conversions, resampling."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations import Demonstration
from drake_dmp.dmp import rotations
from drake_dmp.errors import DemonstrationError, ParameterError

T = np.linspace(0.0, 1.0, 11)
P = np.column_stack([T, T**2, np.sin(T)])


def test_defaults_and_properties():
    d = Demonstration(T + 2.0, P, name="abc")
    assert d.position_columns == ("x", "y", "z")
    assert d.n_samples == 11 and len(d) == 11
    assert d.duration == pytest.approx(1.0)
    assert d.orientations is None and d.quaternions is None and d.euler_zyx is None
    assert "abc" in repr(d) and "x,y,z" in repr(d)
    assert Demonstration(T, P[:, :2]).position_columns == ("x", "y")
    assert Demonstration(T, P[:, 0]).positions.shape == (11, 1)
    assert Demonstration(T, P[:, [0, 2]], position_columns="x,z").position_columns == ("x", "z")


def test_arrays_are_copied_and_read_only():
    p = P.copy()
    d = Demonstration(T, p)
    p[0, 0] = 99.0
    assert d.positions[0, 0] == 0.0
    with pytest.raises(ValueError):
        d.positions[0, 0] = 1.0
    with pytest.raises(ValueError):
        d.t[0] = 1.0


@pytest.mark.parametrize("kwargs, field", [
    ({"t": [0.0, 1.0], "positions": [[0.0], [1.0]]}, "t="),
    ({"t": [0.0, np.nan, 1.0], "positions": np.zeros((3, 1))}, "t[1]=nan"),
    ({"t": [0.0, 0.5, 0.5, 1.0], "positions": np.zeros((4, 1))}, "t[2]=0.5"),
    ({"t": [0.0, 0.6, 0.5, 1.0], "positions": np.zeros((4, 1))}, "t[2]=0.5"),
    ({"t": T, "positions": np.where(np.arange(33).reshape(11, 3) == 7, np.inf, P)}, "positions[2,1]=inf"),
    ({"t": T, "positions": P[:-1]}, "positions='10 rows'"),
    ({"t": T, "positions": P, "position_columns": ("x", "y", "w")}, "position_columns='w'"),
    ({"t": T, "positions": P[:, :2], "position_columns": ("y", "x")}, "position_columns='y,x'"),
    ({"t": T, "positions": P[:, :2], "position_columns": ("x", "y", "z")}, "position_columns='x,y,z'"),
    ({"t": T, "positions": np.zeros((11, 4))}, "positions="),
    ({"t": T, "positions": [["a"]] * 11}, "positions="),
    ({"t": ["0", "b", "1"], "positions": np.zeros((3, 1))}, "t="),
    ({"t": T}, "positions=None"),
    ({"t": T, "orientations": np.tile(np.eye(3), (10, 1, 1))}, "orientations='10 matrices'"),
    ({"t": T, "orientations": np.tile(np.diag([1.0, 1.0, -1.0]), (11, 1, 1))}, "orientations[0]="),
    ({"t": T, "orientations": np.tile(2 * np.eye(3), (11, 1, 1))}, "orientations[0]="),
])
def test_invalid_input_names_field_and_value(kwargs, field):
    with pytest.raises(DemonstrationError) as info:
        Demonstration(**kwargs)
    assert field in str(info.value)


def test_quaternion_constructor_normalises_and_rejects_zero_norm():
    q = np.tile([2.0, 0.0, 0.0, 0.0], (11, 1))
    d = Demonstration.from_quaternions(T, P, q)
    np.testing.assert_allclose(d.orientations, np.tile(np.eye(3), (11, 1, 1)), atol=1e-15)
    q[4] = 0.0
    with pytest.raises(DemonstrationError, match=r"quaternions\[4\]"):
        Demonstration.from_quaternions(T, P, q)


def test_quaternions_are_sign_continuous_and_euler_unwrapped():
    # A full turn about z: the quaternion passes w = 0 and Euler alpha wraps at pi.
    t = np.linspace(0.0, 1.0, 101)
    angles = np.column_stack([2.2 * np.pi * t, 0.1 * t, -0.2 * t])
    d = Demonstration.from_euler_zyx(t, angles=angles)
    q = d.quaternions
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)
    np.testing.assert_allclose(d.euler_zyx, angles, atol=1e-12)


def test_euler_constructor_rejects_nan():
    angles = np.zeros((11, 3))
    angles[3, 2] = np.nan
    with pytest.raises(DemonstrationError, match=r"angles\[3,2\]"):
        Demonstration.from_euler_zyx(T, angles=angles)


@given(st.lists(st.floats(-3.0, 3.0), min_size=4, max_size=4), st.integers(5, 60))
def test_resampling_reproduces_cubics_exactly(coef, n):
    """A cubic spline with not-a-knot ends interpolates any cubic polynomial exactly."""
    rng = np.random.default_rng(n)
    t = np.sort(rng.uniform(0.0, 2.0, 9))
    t = t[np.concatenate([[True], np.diff(t) > 1e-3])]
    assume(t.size >= 5)
    poly = np.polynomial.Polynomial(coef)
    d = Demonstration(t, poly(t)).resampled(n)
    assert d.n_samples == n
    np.testing.assert_allclose(np.diff(d.t), (t[-1] - t[0]) / (n - 1), rtol=1e-9)
    np.testing.assert_allclose(d.positions[:, 0], poly(d.t), atol=1e-9)


def test_slerp_resampling_of_a_constant_rate_rotation_is_exact():
    axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    t = np.array([0.0, 0.2, 0.5, 0.55, 1.0])
    d = Demonstration(t, orientations=Rotation.from_rotvec(2.5 * t[:, None] * axis).as_matrix())
    r = d.resampled(dt=0.01)
    assert r.n_samples == 101
    np.testing.assert_allclose(r.orientations, Rotation.from_rotvec(2.5 * r.t[:, None] * axis).as_matrix(), atol=1e-12)
    assert rotations.orthonormality_error(r.orientations) < 1e-12
    assert r.positions is None


def test_resampling_rejects_bad_arguments():
    d = Demonstration(T, P)
    for kwargs in ({"n_samples": 2}, {"n_samples": 3.5}, {"dt": 0.0}, {"dt": -1.0},
                   {"n_samples": 10, "dt": 0.1}):
        with pytest.raises(ParameterError):
            d.resampled(**kwargs)


def test_random_rotations_survive_quaternion_round_trip():
    r = Rotation.random(50, random_state=3).as_matrix()
    d = Demonstration(np.arange(50.0), orientations=r)
    back = Demonstration.from_quaternions(d.t, quaternions=d.quaternions)
    np.testing.assert_allclose(back.orientations, r, atol=1e-12)
