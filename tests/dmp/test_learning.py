"""LWR, derivatives, robustness (g == y0 axes, empty bases, several demos) and parameter checks."""

import logging

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp import dynamics, so3
from drake_dmp.dmp.derivatives import angular_velocity, time_derivatives
from drake_dmp.dmp.learn import PRESETS, fit
from drake_dmp.dmp.lwr import lwr_weights
from drake_dmp.dmp.rollout import RolloutOptions
from drake_dmp.errors import DemonstrationError, ParameterError


def test_derivatives_on_non_uniform_times():
    t = np.cumsum(np.r_[0.0, 0.01 + 0.005 * np.sin(np.arange(299))])
    y = np.stack([t**2, np.sin(3 * t)], -1)
    v, a = time_derivatives(t, y)
    np.testing.assert_allclose(v[:, 0], 2 * t, atol=1e-9)
    np.testing.assert_allclose(v[:, 1], 3 * np.cos(3 * t), atol=2e-3)
    np.testing.assert_allclose(a[2:-2, 0], 2.0, atol=1e-6)


def test_smoothing_removes_spikes():
    rng = np.random.default_rng(1)
    t = np.linspace(0, 2, 400)
    y = np.sin(t)[:, None] + 1e-3 * rng.normal(size=(400, 1))
    _, a_raw = time_derivatives(t, y)
    _, a_s = time_derivatives(t, y, smooth=0.2)
    truth = -np.sin(t)[:, None]
    assert np.abs(a_s - truth)[20:-20].max() < 0.1 * np.abs(a_raw - truth)[20:-20].max()
    with pytest.raises(ParameterError, match="smooth"):
        time_derivatives(t, y, smooth=-1.0)


def test_angular_velocity_world_frame():
    t = np.linspace(0, 1, 101) ** 1.2  # non-uniform
    w = np.array([0.3, -0.5, 0.9])
    r0 = Rotation.from_euler("ZYX", [0.4, 0.2, -0.1]).as_matrix()
    r = Rotation.from_rotvec(t[:, None] * w).as_matrix() @ r0  # R' = [w]x R with constant world omega
    omega, omega_dot = angular_velocity(t, r)
    np.testing.assert_allclose(omega, np.broadcast_to(w, omega.shape), atol=1e-9)
    np.testing.assert_allclose(omega_dot, 0.0, atol=1e-6)


def test_flat_axis_learns_without_nan_and_keeps_its_shape():
    t = np.linspace(0, 1, 200)
    bump = 0.1 * np.sin(np.pi * t) ** 2
    pos = np.stack([t, np.zeros_like(t), bump], -1)  # y flat, z returns to its start
    model = fit(Demonstration(t, pos), n_basis=40)
    assert model.translation.unit_axes.tolist() == [False, True, True]
    assert np.all(np.isfinite(model.translation.weights))
    traj = model.rollout()
    assert np.all(np.isfinite(traj.positions))
    assert np.abs(traj.positions[:, 1]).max() < 1e-12
    assert np.abs(traj.positions[:, 2] - bump).max() < 0.05 * bump.max()
    moved = model.rollout(start=[0, 1, 2], goal=[2, 1, 2])  # a unit axis is only translated
    np.testing.assert_allclose(moved.positions[:, 2], traj.positions[:, 2] + 2, atol=1e-9)
    for scaling in ("goal_shift", "rotodilation"):
        assert np.all(np.isfinite(fit(Demonstration(t, pos), n_basis=40, scaling=scaling).rollout().positions))


def test_constant_rotation_component_is_a_unit_axis():
    t = np.linspace(0, 1, 200)
    angles = np.stack([0.5 * np.sin(np.pi * t) ** 2, np.zeros_like(t), t], -1)
    model = fit(Demonstration.from_euler_zyx(t, angles=angles), rotation_basis=50)
    assert np.all(np.isfinite(model.orientation.weights))
    traj = model.rollout()
    err = np.linalg.norm(so3.rotation_error(traj.orientations, Demonstration.from_euler_zyx(t, angles=angles)
                                            .orientations), axis=-1)
    assert np.degrees(err.max()) < 2.0


def test_lwr_basis_without_data_is_finite():
    x = np.linspace(0.5, 1.0, 50)
    c = np.array([1.0, 0.75, 1e-3])  # the last basis sees no sample
    w = lwr_weights(x, np.ones((50, 1)), np.ones((50, 1)), np.zeros((50, 1)), c, np.full(3, 1e4))
    assert np.all(np.isfinite(w)) and w[2, 0] == 0.0
    zero = lwr_weights(x, np.ones((50, 1)), np.zeros((50, 1)), np.zeros((50, 1)), c, np.full(3, 10.0))
    assert np.all(np.isfinite(zero))


def test_several_demonstrations_are_stacked():
    a = thesis_demo("nonlinear", 300)
    shifted = Demonstration(2.0 * a.t, a.positions + 1.0)  # the same motion, slower and elsewhere
    model = fit([a, shifted], n_basis=50)
    assert model.duration == pytest.approx(1.0) and model.settings["n_demos"] == 2
    traj = model.rollout(start=shifted.positions[0], goal=shifted.positions[-1], duration=2.0)
    err = (np.abs(traj.positions - shifted.positions) / np.ptp(a.positions, axis=0)).max()
    assert err < 0.02  # mostly the start-from-rest transient
    # in canonical time both give the same targets, so the stacked fit equals the single one
    np.testing.assert_allclose(model.translation.weights, fit(a, n_basis=50).translation.weights, rtol=1e-8)


def test_learning_is_consistent_with_the_rollout():
    """The targets of 2.16 fed back through the acceleration formula give the demo's omega_dot."""
    demo = thesis_demo("euler_nonlinear")
    model = fit(demo, rotation_basis=100)
    o = model.orientation
    tau = model.tau()
    err = so3.rotation_error(o.goal, demo.orientations)
    omega, omega_dot = angular_velocity(demo.t, demo.orientations)
    target = dynamics.forcing_target(err, omega, omega_dot, tau, o.gains.alpha_y_dot, o.gains.alpha_y)
    s, b = o.scaling_terms(o.start, o.goal)
    x = np.exp(-o.gains.alpha_x * demo.t / tau)
    fitted = dynamics.forcing(x, o.weights, o.basis.centers, o.basis.widths, s, b)
    mid = slice(20, -20)
    rel = np.abs(fitted - target)[mid].max() / np.abs(target)[mid].max()
    assert rel < 0.05


def test_quaternion_and_matrix_dmps_agree():
    demo = thesis_demo("euler_nonlinear")
    rg = Rotation.from_euler("ZYX", [0.3, -0.6, 1.1]).as_matrix()
    a = fit(demo, rotation_basis=60, orientation="matrix").rollout(goal_orientation=rg)
    b = fit(demo, rotation_basis=60, orientation="quaternion").rollout(goal_orientation=rg)
    np.testing.assert_allclose(a.orientations, b.orientations, atol=1e-9)
    np.testing.assert_allclose(a.quaternions, b.quaternions, atol=1e-9)


@pytest.mark.parametrize("kwargs, field", [
    ({"n_basis": 0}, "n_basis"), ({"n_basis": 2.5}, "n_basis"), ({"n_basis": True}, "n_basis"),
    ({"rotation_basis": -3}, "rotation_basis"), ({"orientation": "euler"}, "orientation"),
    ({"preset": "fast"}, "preset"), ({"scaling": "warp"}, "scaling"), ({"alpha_x": -1.0}, "alpha_x"),
    ({"phase_horizon": 0.0}, "phase_horizon"), ({"bogus": 1}, "bogus"), ({"placement": "random"}, "placement"),
    ({"smooth": 0.0}, "smooth"),
])
def test_bad_parameters_raise_parameter_error(kwargs, field):
    demo = Demonstration.from_euler_zyx(np.linspace(0, 1, 50), positions=np.random.default_rng(0).normal(size=(50, 2)),
                                        angles=np.zeros((50, 3)), position_columns=("x", "z"))
    with pytest.raises(ParameterError, match=field):
        fit(demo, **kwargs)


def test_bad_rollout_arguments_and_duck_typed_demos():
    model = fit(thesis_demo("linear", 50), n_basis=10)
    for kwargs, field in (({"goal": [1, 2]}, "goal"), ({"duration": 0}, "duration"), ({"samples": 1}, "samples"),
                          ({"method": "euler"}, "method"), ({"options": RolloutOptions(start_velocity=[np.nan] * 3)}, "start_velocity"),
                          ({"goal_orientation": np.eye(3)}, "orientation"),
                          ({"samples": 10_000_001}, "samples=10000001: must be at most")):
        with pytest.raises(ParameterError, match=field):
            model.rollout(**kwargs)
    rot = fit(thesis_demo("euler_linear", 50), rotation_basis=10)
    with pytest.raises(ParameterError, match="goal_orientation"):
        rot.rollout(goal_orientation=[0, 0, 0, 0])
    with pytest.raises(ParameterError, match="goal_orientation"):
        rot.rollout(goal_orientation=2 * np.eye(3))

    class Bare:  # any object with the four attributes is a demonstration
        t = np.array([0.0, 0.5, 0.5])
        positions = np.zeros((3, 1))
        position_columns = ("x",)
        orientations = None

    with pytest.raises(DemonstrationError, match="t"):
        fit(Bare())
    assert set(PRESETS) == {"thesis", "default"} and all(p.doc for p in PRESETS.values())


def test_banded_basis_evaluation_equals_the_dense_formula():
    from drake_dmp.dmp import basis

    rng = np.random.default_rng(3)
    for placement, n, horizon, overlap in (("even", 800, 5.0, 0.7), ("even", 300, 1.0, 0.15), ("thesis", 800, 1.0, 0.7)):
        c, h = basis.centers_and_widths(n, 1.0, horizon, placement, overlap)
        x = np.concatenate([np.exp(-rng.uniform(-0.2, 1.3 * horizon, 600)), [0.0, 1.0]])  # inside and outside
        w = rng.normal(size=(n, 3)) * 50
        np.testing.assert_allclose(basis.weighted_mean(x, c, h, w), basis.normalized_activations(x, c, h) @ w,
                                   rtol=0, atol=1e-12)
        cols = rng.normal(size=(x.size, 2))
        dense = (cols.T @ basis.activations(x, c, h)).T
        np.testing.assert_allclose(basis.activation_sums(x, c, h, cols), dense, rtol=0, atol=1e-12 * np.abs(dense).max())


def test_thesis_preset_is_2_6_2_7_and_2_9_verbatim():
    demo = thesis_demo("nonlinear", 120)
    n = 12
    model = fit(demo, n_basis=n, preset="thesis")
    p = model.translation
    horizon = demo.t[-1]
    k = np.arange(1, n + 1)
    np.testing.assert_allclose(p.basis.centers, np.exp(-k / n * horizon))  # 2.6, x = exp(-t)
    np.testing.assert_allclose(p.basis.widths, n**1.5 / p.basis.centers)  # 2.7
    assert model.phase_horizon == horizon and model.tau() == 1.0
    # 2.8 and 2.9/2.10 written out, one basis and one axis at a time
    y, t = demo.positions, demo.t
    v, a = time_derivatives(t, y)
    g, y0 = y[-1], y[0]
    x = np.exp(-t)
    for d in range(3):
        f_in = a[:, d] - 25.0 * (4.0 * (g[d] - y[:, d]) - v[:, d])
        s = x * (g[d] - y0[d])
        for j in range(n):
            psi = np.exp(-p.basis.widths[j] * (x - p.basis.centers[j]) ** 2)
            assert p.weights[j, d] == pytest.approx((s * psi) @ f_in / ((s * psi) @ s), rel=1e-9)


def test_thesis_preset_warns_on_a_long_demonstration(caplog):
    """H = T: a 60 s demonstration ends at x = e^-60 and is not imitated; the default preset is."""
    t = np.linspace(0.0, 60.0, 600)
    demo = Demonstration(t, np.stack([np.sin(t / 10), t / 60, np.cos(t / 20)], -1))
    errors = {}
    for preset in ("thesis", "default"):
        caplog.clear()
        with caplog.at_level(logging.WARNING, logger="drake_dmp.dmp.learn"):
            traj = fit(demo, preset=preset).rollout()
        errors[preset] = float((np.abs(traj.positions - demo.positions).max(0) / np.ptp(demo.positions, 0)).max())
        warned = [r.getMessage() for r in caplog.records if "alpha_x * T = 60" in r.getMessage()]
        assert bool(warned) == (preset == "thesis") and all("preset='default'" in w for w in warned)
    assert errors["thesis"] > 0.3 and errors["default"] < 0.05
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="drake_dmp.dmp.learn"):
        fit(thesis_demo("linear", 50), preset="thesis")  # the thesis's own 1 s demos: no warning
    assert not caplog.records


def test_messages_show_plain_numbers():
    with pytest.raises(DemonstrationError) as info:
        Demonstration([0.0, 2.0, 1.0, 3.0], np.zeros(4))
    assert str(info.value) == "t[2]=1.0: times must increase strictly (decreasing: t[1]=2.0)"
    from drake_dmp.errors import field_error

    assert str(field_error(ParameterError, "x", np.float64(2.5), "why")) == "x=2.5: why"
    assert str(field_error(ParameterError, "v", np.array([1.0, 2.0]), "why")) == "v=[1.0, 2.0]: why"
