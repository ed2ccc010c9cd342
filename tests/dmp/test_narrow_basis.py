"""More (and narrower) bases than the samples resolve: fit warns, naming the count."""

import logging

import numpy as np
import pytest

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp.learn import fit


def messages(caplog, demo, **kwargs):
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="drake_dmp.dmp.learn"):
        model = fit(demo, **kwargs)
    return model, [r.getMessage() for r in caplog.records]


@pytest.mark.parametrize("regression", ["lwr", "global"])
def test_bases_much_narrower_than_the_sample_spacing_warn(caplog, regression):
    demo = thesis_demo("nonlinear", 20)
    model, warned = messages(caplog, demo, n_basis=800, regression=regression)
    assert any(m.startswith("n_basis=800:") and "sample spacing" in m for m in warned), warned
    dense = thesis_demo("nonlinear", 2000)
    err = np.abs(model.rollout(samples=2000).positions - dense.positions).max()
    assert err > 0.3 * np.ptp(dense.positions, axis=0).max()  # the shape is lost indeed (measured 77 %)
    _, quiet = messages(caplog, demo, n_basis=20, regression=regression)  # sigma / dt = 0.7
    assert not quiet, quiet


def test_the_rotation_count_is_named_for_orientation_kinds(caplog):
    r = thesis_demo("euler_nonlinear", 20)
    demo = Demonstration(r.t, None, r.orientations)
    for kind in ("quaternion", "axes"):
        _, warned = messages(caplog, demo, rotation_basis=800, orientation=kind)
        assert any(m.startswith("rotation_basis=800:") for m in warned), (kind, warned)
