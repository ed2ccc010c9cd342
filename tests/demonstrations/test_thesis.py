"""The six function-generated demonstrations of thesis 3.1.1."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations import thesis_cases, thesis_demo
from drake_dmp.errors import ParameterError


def test_cases_carry_the_thesis_hyperparameters():
    cases = thesis_cases()
    assert list(cases) == ["linear", "sine", "nonlinear", "euler_linear", "euler_sine", "euler_nonlinear"]
    assert [c.n_basis for c in cases.values()] == [50, 100, 100, 100, 100, 100]
    assert [c.n_samples for c in cases.values()] == [500, 500, 500, 200, 200, 200]


@pytest.mark.parametrize("name", list(thesis_cases()))
def test_default_sampling_is_the_thesis_count_on_one_second(name):
    d = thesis_demo(name)
    assert d.n_samples == thesis_cases()[name].n_samples
    assert d.t[0] == 0.0 and d.t[-1] == 1.0
    assert (d.positions is None) == name.startswith("euler_")
    assert (d.orientations is None) == (not name.startswith("euler_"))


def test_translational_values_follow_the_printed_formulas():
    t = 0.5
    np.testing.assert_allclose(thesis_demo("linear", 3).positions[1], [0.65, 0.65, 0.65])
    np.testing.assert_allclose(thesis_demo("sine", 3).positions[1],
                               [np.cos(0.04), np.sin(0.06), -np.sin(0.05)])
    e = np.exp(-0.02 * t)
    np.testing.assert_allclose(thesis_demo("nonlinear", 3).positions[1],
                               [0.2 * np.cos(0.04) + 0.9 * e + 0.04,
                                0.3 * np.sin(0.06) + 0.85 * e + 0.05,
                                0.4 * np.sin(0.05) + 0.8 * e + 0.06])


@pytest.mark.parametrize("name", ["linear", "sine", "nonlinear"])
def test_euler_demos_are_the_same_functions_as_angles(name):
    d = thesis_demo("euler_" + name, n_samples=50)
    p = thesis_demo(name, n_samples=50).positions
    np.testing.assert_allclose(d.orientations, Rotation.from_euler("ZYX", p).as_matrix(), atol=1e-15)
    # on [0, 1] s every beta stays below pi/2, so the Euler angles come back unchanged
    np.testing.assert_allclose(d.euler_zyx, p, atol=1e-12)
    assert thesis_demo("euler_" + name, n_samples=50, duration=2.0).duration == 2.0


@pytest.mark.parametrize("kwargs", [{"name": "spiral"}, {"name": "linear", "n_samples": 2},
                                    {"name": "linear", "duration": 0.0}])
def test_bad_arguments(kwargs):
    with pytest.raises(ParameterError):
        thesis_demo(**kwargs)
