"""The six function-generated cases of thesis 3.1.1 with its N_bfs / N_pts, both presets.

Acceptance (thesis 3.1): error < 5 % of the range per axis in translation, < 5 deg in
rotation.  The measured errors are printed (``pytest -s``) and attached as test properties.
The rollouts start at rest (the thesis's assumption) although the linear and sine
demonstrations start moving, so most of the remaining error is the start transient.
"""

import logging

import numpy as np
import pytest

from drake_dmp.demonstrations.thesis import thesis_cases, thesis_demo
from drake_dmp.dmp import rotations, so3
from drake_dmp.dmp.learn import fit
from drake_dmp.dmp.rollout import RolloutOptions

log = logging.getLogger(__name__)
CASES = thesis_cases()
TRANSLATION = [n for n, c in CASES.items() if c.kind == "translation"]
ROTATION = [n for n, c in CASES.items() if c.kind == "rotation"]


def translation_error(traj, demo) -> np.ndarray:
    """Per-sample max over axes of |error| / range, in %."""
    rng = np.ptp(demo.positions, axis=0)
    return 100 * (np.abs(traj.positions - demo.positions) / rng).max(axis=1)


def rotation_error_deg(traj, demo) -> np.ndarray:
    return np.degrees(np.linalg.norm(so3.rotation_error(traj.orientations, demo.orientations), axis=-1))


@pytest.mark.parametrize("preset", ["default", "thesis"])
@pytest.mark.parametrize("name", TRANSLATION)
def test_translation_case(name, preset, record_property):
    case = CASES[name]
    demo = thesis_demo(name)
    assert demo.n_samples == case.n_samples
    traj = fit(demo, n_basis=case.n_basis, preset=preset).rollout()
    err = translation_error(traj, demo)
    record_property("max_error_percent_of_range", float(err.max()))
    print(f"\n{name:10s} {preset:8s} N_bfs={case.n_basis} N_pts={case.n_samples}: max {err.max():.3f} % of range")
    assert err.max() < 5.0
    assert err.max() < 3.5  # well inside the thesis's acceptance


@pytest.mark.parametrize("preset", ["default", "thesis"])
@pytest.mark.parametrize("name", ROTATION)
def test_rotation_case(name, preset, record_property):
    case = CASES[name]
    demo = thesis_demo(name)
    for kind in ("matrix", "quaternion", "axes"):
        traj = fit(demo, rotation_basis=case.n_basis, orientation=kind, preset=preset).rollout()
        err = rotation_error_deg(traj, demo)
        euler = np.abs(traj.euler_zyx - demo.euler_zyx).max()
        record_property(f"{kind}_max_error_deg", float(err.max()))
        print(f"\n{name:16s} {preset:8s} {kind:10s}: max {err.max():.3f} deg (Euler {np.degrees(euler):.3f} deg)")
        assert err.max() < 5.0 and np.degrees(euler) < 5.0
        assert rotations.orthonormality_error(traj.orientations) < 1e-9


def test_default_preset_imitates_the_end_as_well_as_the_middle():
    demo = thesis_demo("nonlinear")
    n = demo.n_samples

    def middle_and_end(**kwargs):
        err = translation_error(fit(demo, n_basis=100, **kwargs).rollout(), demo)
        return err[n // 5: -n // 5].max(), err[-n // 10:].max()

    for regression in ("global", "lwr"):  # the default preset's, and the thesis's LWR
        middle, end = middle_and_end(preset="default", regression=regression)
        print(f"\ndefault ({regression}): middle {middle:.4f} %, end {end:.4f} %")
        assert end <= 1.5 * middle
    # the width rule 2.7 with a phase that decays to exp(-5): late bases too wide, and LWR's local
    # averages over them imitate the end badly (4.6 % vs 0.1 %, measured)
    middle_27, end_27 = middle_and_end(preset="default", placement="thesis", regression="lwr")
    print(f"2.7 widths, H = 5, LWR: middle {middle_27:.3f} %, end {end_27:.3f} %")
    assert end_27 > 3 * middle_27 and end_27 > 10 * end
    # the global regression fits the same wide bases jointly: the end is imitated (0.014 %)
    middle_g, end_g = middle_and_end(preset="default", placement="thesis", regression="global")
    print(f"2.7 widths, H = 5, global: middle {middle_g:.4f} %, end {end_g:.4f} %")
    assert end_g < end_27 / 100


def test_start_velocity_removes_the_start_transient():
    demo = thesis_demo("linear")
    model = fit(demo, n_basis=50, preset="thesis")
    v0 = np.full(3, 1.3)
    at_rest = translation_error(model.rollout(), demo).max()
    moving = translation_error(model.rollout(options=RolloutOptions(start_velocity=v0)), demo).max()
    print(f"\nlinear/thesis: at rest {at_rest:.3f} %, with the demo's start velocity {moving:.3f} %")
    assert moving < 0.5 * at_rest
