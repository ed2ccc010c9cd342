"""The Drake quaternion DMP reproduces turns beyond a half turn as the numpy rollout does."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import so3
from drake_dmp.dmp.learn import fit
from drake_dmp.systems.simulate import simulate_dmp


def _turn(degrees: float) -> Demonstration:
    t = np.linspace(0.0, 2.0, 150)
    s = t / 2.0
    angle = np.radians(degrees) * (10 * s**3 - 15 * s**4 + 6 * s**5)
    r0 = Rotation.from_euler("ZYX", [0.3, -0.2, 0.5]).as_matrix()
    return Demonstration(t, None, Rotation.from_rotvec(angle[:, None] * np.array([0.0, 0.6, 0.8])).as_matrix() @ r0)


@pytest.mark.parametrize("degrees", [179.9, 181.0, 200.0, 300.0])
def test_drake_quaternion_dmp_reproduces_turns_beyond_a_half_turn(degrees):
    demo = _turn(degrees)
    model = fit(demo, orientation="quaternion")
    for traj in (simulate_dmp(model), simulate_dmp(model, integrator="thesis")):
        err = np.degrees(np.linalg.norm(so3.rotation_error(traj.orientations, demo.orientations), axis=-1))
        assert err.max() < 5.0 and err[-1] < 0.25, (err.max(), err[-1])  # thesis: first order
    np.testing.assert_allclose(simulate_dmp(model).orientations, model.rollout().orientations, atol=1e-5)
