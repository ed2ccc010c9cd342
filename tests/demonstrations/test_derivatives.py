"""Demonstration derivatives (through drake_dmp.dmp.derivatives), with and without smoothing."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations import Demonstration
from drake_dmp.errors import ParameterError

T = np.linspace(0.0, 2.0, 401)
P = np.column_stack([np.sin(3 * T), 0.5 * T**2])


def test_smooth_data_derivatives_are_accurate():
    d = Demonstration(T, P)
    np.testing.assert_allclose(d.velocities, np.column_stack([3 * np.cos(3 * T), T]), atol=2e-3)
    inner = slice(2, -2)
    np.testing.assert_allclose(d.accelerations[inner],
                               np.column_stack([-9 * np.sin(3 * T), np.ones_like(T)])[inner], atol=2e-2)


def test_smoothing_tames_joystick_spikes():
    """Sparse one-sample spikes (as in the thesis's joystick data) wreck plain differences."""
    rng = np.random.default_rng(0)
    spiky = P.copy()
    idx = rng.choice(np.arange(10, 390), 12, replace=False)
    spiky[idx, 0] += rng.choice([-1, 1], 12) * 0.02
    d = Demonstration(T, spiky)
    truth = 3 * np.cos(3 * T)
    inner = slice(20, -20)
    raw = np.abs(d.velocities[inner, 0] - truth[inner]).max()
    smooth = np.abs(d.differentiated(smooth=0.2).velocities[inner, 0] - truth[inner]).max()
    assert raw > 1.5 and smooth < 0.3 * raw
    acc_raw = np.abs(d.accelerations[inner, 0] + 9 * np.sin(3 * T[inner])).max()
    acc_smooth = np.abs(d.differentiated(smooth=0.2).accelerations[inner, 0] + 9 * np.sin(3 * T[inner])).max()
    assert acc_smooth < 0.05 * acc_raw


def test_angular_velocity_of_a_constant_rate_rotation():
    axis = np.array([0.0, 0.6, 0.8])
    d = Demonstration(T, orientations=Rotation.from_rotvec(1.7 * T[:, None] * axis).as_matrix())
    np.testing.assert_allclose(d.angular_velocities, np.tile(1.7 * axis, (T.size, 1)), atol=1e-9)
    np.testing.assert_allclose(d.differentiated(smooth=0.1).angular_velocities, np.tile(1.7 * axis, (T.size, 1)), atol=1e-9)


def test_missing_parts_and_bad_window():
    assert Demonstration(T, orientations=np.tile(np.eye(3), (T.size, 1, 1))).velocities is None
    assert Demonstration(T, P).angular_velocities is None
    with pytest.raises(ParameterError, match="smooth=-1"):
        Demonstration(T, P).differentiated(smooth=-1.0)
