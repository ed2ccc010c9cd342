"""The global (joint ridge) regression of the weights next to LWR (thesis 2.28): lwr.global_weights."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_dmp import fit
from drake_dmp.demonstrations import Demonstration, thesis_demo
from drake_dmp.dmp import dynamics
from drake_dmp.dmp.basis import banded_normalized, centers_and_widths, normalized_activations
from drake_dmp.dmp.lwr import global_weights, lwr_weights
from drake_dmp.dmp.model import Basis, DmpModel, load
from drake_dmp.errors import ModelFileError, ParameterError


def _dense_reference(x, f, s_diag, b, basis, ridge):
    """The module doc's problem written densely: prior = LWR, (G + Lambda) (w - prior) = A^T r - G prior."""
    phi = normalized_activations(x, basis.centers, basis.widths)
    prior = lwr_weights(x, f, s_diag, b, basis.centers, basis.widths)
    out = np.empty_like(prior)
    for d in range(f.shape[1]):
        a = (x * s_diag[:, d])[:, None] * phi
        g = a.T @ a
        dg = np.diag(g)
        lam = np.diag(ridge * (dg + 1e-12 * dg.max()) + 1e-300)
        out[:, d] = prior[:, d] + np.linalg.solve(g + lam, a.T @ (f[:, d] - x * b[:, d]) - g @ prior[:, d])
    return out


@settings(max_examples=25, deadline=None)
@given(n=st.integers(3, 60), extra=st.integers(0, 300), placement=st.sampled_from(["even", "thesis"]),
       seed=st.integers(0, 2**31), two_demos=st.booleans())
def test_global_regression_reproduces_a_forcing_built_from_known_weights(n, extra, placement, seed, two_demos):
    rng = np.random.default_rng(seed)
    horizon = 5.0 if placement == "even" else 1.0
    basis = Basis.make(n, 1.0, horizon, placement)
    m = 4 * n + extra
    t = np.linspace(0.0, horizon, m)
    x = np.exp(-t)
    w_true = rng.normal(size=(n, 2)) * 10.0
    scales = [rng.uniform(0.5, 3.0, 2) * rng.choice([-1, 1], 2)]
    offsets = [rng.normal(size=2)]
    if two_demos:  # stacked demonstrations, each with its own S and b (like LWR's 2.9 rows)
        x = np.concatenate([x, np.exp(-t[::2])])
        scales.append(rng.uniform(0.5, 3.0, 2))
        offsets.append(rng.normal(size=2))
    sizes = [m] + ([x.size - m] if two_demos else [])
    s_diag = np.concatenate([np.tile(s, (k, 1)) for s, k in zip(scales, sizes)])
    b = np.concatenate([np.tile(o, (k, 1)) for o, k in zip(offsets, sizes)])
    parts, lo = [], 0
    for s, o, k in zip(scales, offsets, sizes):
        parts.append(dynamics.forcing(x[lo:lo + k], w_true, basis.centers, basis.widths, np.diag(s), o))
        lo += k
    f = np.concatenate(parts)
    w = global_weights(x, f, s_diag, b, basis.centers, basis.widths, ridge=1e-12)
    assert np.all(np.isfinite(w))
    lo, scale = 0, np.abs(f).max()
    for s, o, k in zip(scales, offsets, sizes):
        again = dynamics.forcing(x[lo:lo + k], w, basis.centers, basis.widths, np.diag(s), o)
        np.testing.assert_allclose(again, f[lo:lo + k], atol=1e-6 * scale)
        lo += k


@pytest.mark.parametrize("placement", ["even", "thesis"])
@pytest.mark.parametrize("n, m", [(30, 300), (800, 500), (200, 40)])
def test_banded_solution_is_the_dense_one(placement, n, m):
    """The band (solveh_banded) gives the dense normal equations' answer, also with more bases than samples."""
    rng = np.random.default_rng(n + m)
    horizon = 5.0 if placement == "even" else 1.0
    basis = Basis.make(n, 1.0, horizon, placement)
    x = np.exp(-np.linspace(0.0, horizon, m))
    f = rng.normal(size=(m, 2)) * 10.0
    s_diag = np.tile(rng.uniform(0.5, 2.0, 2), (m, 1))
    b = np.tile(rng.normal(size=2), (m, 1))
    w = global_weights(x, f, s_diag, b, basis.centers, basis.widths, ridge=1e-6)
    ref = _dense_reference(x, f, s_diag, b, basis, 1e-6)
    assert np.all(np.isfinite(w))
    np.testing.assert_allclose(w, ref, atol=1e-7 * np.abs(ref).max())


@pytest.mark.parametrize("placement, horizon", [("even", 5.0), ("thesis", 1.0), ("thesis", 10.0)])
@pytest.mark.parametrize("outside", [False, True])
def test_banded_activations_are_the_dense_ones(placement, horizon, outside):
    """The band of phi (and sum psi) is the dense formula; samples far outside the basis fall back to dense."""
    c, h = centers_and_widths(200, 1.0, horizon, placement)
    x = np.exp(-np.linspace(0.0, horizon, 400))
    if outside:
        x = np.concatenate([x, [1.5, 3.0, 1e-9, 0.0]])
    order, start, phi, total = banded_normalized(x, c, h)
    if outside:
        assert phi.shape[1] == c.size  # the dense fallback
    elif placement == "even":
        assert phi.shape[1] < c.size / 4  # a band (2.7's thesis widths overlap too much for one)
    full = np.zeros((x.size, c.size))
    for i in range(x.size):
        full[i, order[start[i]: start[i] + phi.shape[1]]] = phi[i]
    np.testing.assert_allclose(full, normalized_activations(x, c, h), atol=1e-15)
    psi = np.exp(-h * (x[:, None] - c) ** 2).sum(axis=1)
    np.testing.assert_allclose(total, psi, rtol=1e-14)


def test_more_bases_than_samples_stays_finite_and_near_the_lwr_shape():
    """Underdetermined (n = 800 on 60 samples): the basis functions between samples keep the LWR weights."""
    demo = thesis_demo("nonlinear", n_samples=60)
    lwr = fit(demo, n_basis=800, regression="lwr")
    glob = fit(demo, n_basis=800, regression="global")
    wl, wg = lwr.translation.weights, glob.translation.weights
    assert np.all(np.isfinite(wg))
    assert np.abs(wg).max() <= 2.0 * np.abs(wl).max()
    err = np.abs(glob.rollout(samples=60).positions - demo.positions).max()
    assert err <= 2.0 * np.abs(lwr.rollout(samples=60).positions - demo.positions).max()


def test_global_fits_the_10_s_demonstration_where_lwr_smooths_it():
    """The nonlinear function over 10 s with n = 100 (LWR 3.7e-2 m RMS, mp's Euler 7.3e-3)."""
    demo = thesis_demo("nonlinear", duration=10.0)
    rms = {}
    for reg in ("lwr", "global"):
        traj = fit(demo, n_basis=100, regression=reg).rollout(samples=demo.n_samples)
        rms[reg] = float(np.sqrt(np.mean(np.sum((traj.positions - demo.positions) ** 2, axis=1))))
    assert rms["global"] < 2e-3 and rms["lwr"] > 1e-2


@pytest.mark.parametrize("kind", ["matrix", "quaternion", "axes"])
def test_orientation_kinds_go_through_the_same_regression(kind):
    rot = thesis_demo("euler_nonlinear")
    pos = thesis_demo("nonlinear", n_samples=rot.n_samples)
    demo = Demonstration(rot.t, pos.positions, rot.orientations)
    errs = {}
    for reg in ("lwr", "global"):
        model = fit(demo, n_basis=50, rotation_basis=50, orientation=kind, regression=reg)
        assert model.regression == reg
        r = model.rollout(samples=rot.n_samples).orientations
        cos = (np.einsum("tij,tij->t", r, rot.orientations) - 1.0) / 2.0
        errs[reg] = float(np.arccos(np.clip(cos, -1.0, 1.0)).max())
    assert errs["global"] <= errs["lwr"] + 1e-4


def test_regression_is_saved_and_old_files_mean_lwr(tmp_path):
    demo = thesis_demo("nonlinear", n_samples=200)
    model = fit(demo, n_basis=40, regression="global")
    back = load(model.save(tmp_path / "m.json"))
    assert back.regression == "global"
    np.testing.assert_array_equal(back.translation.weights, model.translation.weights)
    data = json.loads((tmp_path / "m.json").read_text())
    del data["regression"]  # a file written before the option existed
    assert DmpModel.from_dict(data).regression == "lwr"
    data["regression"] = "ridge"
    with pytest.raises(ModelFileError, match="regression"):
        DmpModel.from_dict(data)


def test_unknown_regression_and_a_singular_problem_are_parameter_errors():
    with pytest.raises(ParameterError, match="regression='pinv'"):
        fit(thesis_demo("nonlinear", n_samples=50), n_basis=10, regression="pinv")
    with pytest.raises(ParameterError, match="ridge=0.0: the global regression's normal matrix is singular"):
        fit(thesis_demo("nonlinear", n_samples=60), n_basis=800, regression="global", ridge=0.0)
