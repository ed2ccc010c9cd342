"""The thesis's fixed step is refused where it diverges, in the numpy rollout too."""

from functools import cache

import numpy as np
import pytest

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import dynamics
from drake_dmp.dmp.learn import fit
from drake_dmp.errors import ParameterError


@cache
def model(orientation: str | None):
    """A translation-only model, or an orientation-only one (each part's thesis branch on its own)."""
    if orientation is None:
        return fit(thesis_demo("nonlinear", 200), n_basis=20)
    r = thesis_demo("euler_nonlinear", 200)
    return fit(Demonstration(r.t, None, r.orientations), rotation_basis=20, orientation=orientation)


@pytest.mark.parametrize("orientation", [None, "matrix", "quaternion", "log_quaternion", "axes"])
def test_numpy_thesis_rollout_refuses_a_diverging_step_naming_samples(orientation):
    """Was |y| ~ 1.6e13 m at 12 samples, silently."""
    m = model(orientation)
    with pytest.raises(ParameterError, match=r"samples=12: .*duration="):
        m.rollout(samples=12, method="thesis")
    traj = m.rollout(samples=200, method="thesis")  # alpha_y_dot dt / tau = 0.63, well below 1.75
    assert np.isfinite(traj.positions if orientation is None else traj.orientations).all()


def test_the_check_is_jurys_conditions_at_the_edge():
    """Default gains (25, 4): stable iff alpha_y_dot dt / tau < 1.75 (K = D^2 / 6.25 < 4 - 2 D)."""
    tau = 1.0
    dynamics.check_thesis_step(1.74 / 25.0, tau, 25.0, 4.0)
    with pytest.raises(ParameterError, match="time_step"):
        dynamics.check_thesis_step(1.76 / 25.0, tau, 25.0, 4.0)
