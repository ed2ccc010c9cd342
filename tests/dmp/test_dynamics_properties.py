"""Properties of the DMP formulas: inverse targets, convergence, invariances."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.dmp import dynamics, rotations
from drake_dmp.dmp.learn import fit

finite = st.floats(-10, 10)


@given(arrays(float, 3, elements=finite), arrays(float, 3, elements=finite), arrays(float, 3, elements=finite),
       st.floats(0.05, 5.0), st.floats(1.0, 50.0), st.floats(0.5, 10.0))
def test_forcing_target_inverts_transformation_acceleration(e, v, a, tau, ay_dot, ay):
    f = dynamics.forcing_target(e, v, a, tau, ay_dot, ay)
    back = dynamics.transformation_acceleration(e, v, f, tau, ay_dot, ay)
    np.testing.assert_allclose(back, a, atol=1e-9 * (1 + np.abs(f).max() / tau**2))


_MODEL = fit(thesis_demo("nonlinear", 200), n_basis=30)


@given(arrays(float, (30, 3), elements=st.floats(-30, 30)), arrays(float, 3, elements=st.floats(-2, 2)),
       arrays(float, 3, elements=st.floats(-2, 2)))
def test_any_weights_converge_to_the_goal(weights, y0, g):
    _MODEL.translation.weights = weights
    traj = _MODEL.rollout(start=y0, goal=g, samples=200)
    assert np.all(np.isfinite(traj.positions))
    scale = max(float(np.abs(g - y0).max()), 1e-3)
    # the forcing carries a factor x, which is exp(-5) at the end of the default time base
    assert np.abs(traj.positions[-1] - g).max() < 0.06 * scale + 1e-9
    assert np.abs(traj.velocities[-1]).max() < 0.6 * scale + 1e-9


@given(arrays(float, 3, elements=st.floats(-5, 5)))
def test_translation_invariance(offset):
    model = fit(thesis_demo("sine", 100), n_basis=20)
    p = model.translation
    base = model.rollout()
    moved = model.rollout(start=p.start + offset, goal=p.goal + offset)
    np.testing.assert_allclose(moved.positions, base.positions + offset, atol=1e-9)
    np.testing.assert_allclose(moved.velocities, base.velocities, atol=1e-9)


def test_goal_shift_scaling_does_not_amplify_a_barely_moving_axis():
    demo = thesis_demo("sine")  # x moves by -0.003 only
    goal = demo.positions[-1] + [0.5, 0.0, 0.0]
    per_axis = fit(demo, n_basis=50).rollout(goal=goal)
    shift = fit(demo, n_basis=50, scaling="goal_shift").rollout(goal=goal)
    for traj in (per_axis, shift):
        assert np.abs(traj.positions[-1] - goal).max() < 0.01
    overshoot = lambda tr: float(np.max(tr.positions[:, 0]) - max(goal[0], demo.positions[0, 0]))
    assert overshoot(shift) < 0.05 and overshoot(shift) < overshoot(per_axis)


def test_rotodilation_rotates_and_dilates_the_whole_path():
    demo = thesis_demo("nonlinear")
    model = fit(demo, n_basis=50, scaling="rotodilation")
    base = model.rollout()
    y0, g = model.translation.start, model.translation.goal
    rot = dynamics.minimal_rotation(g - y0, [1.0, -2.0, 0.5])
    new_goal = y0 + 1.7 * rot @ (g - y0)
    traj = model.rollout(goal=new_goal)
    np.testing.assert_allclose(traj.positions, y0 + 1.7 * (base.positions - y0) @ rot.T, atol=1e-8)


_EULER = thesis_demo("euler_nonlinear", 100)
_MATRIX = fit(_EULER, rotation_basis=40, orientation="matrix")
_QUAT = fit(_EULER, rotation_basis=40, orientation="quaternion")


@given(arrays(float, 3, elements=st.floats(-1.4, 1.4)), arrays(float, 3, elements=st.floats(-1.4, 1.4)))
def test_quaternion_and_matrix_dmps_agree_for_any_start_and_goal(start, goal):
    from drake_dmp.dmp import so3

    r0, rg = Rotation.from_euler("ZYX", start).as_matrix(), Rotation.from_euler("ZYX", goal).as_matrix()
    if np.linalg.norm(so3.rotation_error(rg, r0)) > 3.0:  # near pi the two errors may pick other ways round
        return
    a = _MATRIX.rollout(start_orientation=r0, goal_orientation=rg)
    b = _QUAT.rollout(start_orientation=rotations.matrix_to_quat(r0), goal_orientation=rotations.matrix_to_quat(rg))
    np.testing.assert_allclose(a.orientations, b.orientations, atol=1e-8)
    assert rotations.orthonormality_error(b.orientations) < 1e-9


@given(st.lists(st.sampled_from(["move", "flat", "return"]), min_size=1, max_size=3),
       st.sampled_from(["per_axis", "goal_shift", "rotodilation"]), st.sampled_from(["default", "thesis"]))
def test_no_nan_when_g_equals_y0(kinds, scaling, preset):
    from drake_dmp.demonstrations.types import Demonstration

    t = np.linspace(0, 1, 60)
    shapes = {"move": t**2, "flat": np.full_like(t, 0.3), "return": np.sin(np.pi * t)}
    pos = np.stack([shapes[k] for k in kinds], -1)
    model = fit(Demonstration(t, pos), n_basis=15, scaling=scaling, preset=preset)
    assert np.all(np.isfinite(model.translation.weights))
    for goal in (pos[-1], pos[-1] + 0.5, pos[0]):
        traj = model.rollout(goal=goal)
        assert np.all(np.isfinite(traj.positions)) and np.all(np.isfinite(traj.accelerations))


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["even", "thesis"]), st.integers(5, 900), st.floats(0.1, 2.0), st.floats(0.5, 8.0),
       st.floats(-0.5, 0.5), st.floats(0.5, 1.5), st.integers(2, 3000), st.booleans())
def test_blocked_forcing_equals_the_dense_formula(placement, n, overlap, horizon, t_lo, t_hi, samples, rising):
    """A rollout's monotone phase grid takes the blocked path: equal to 2.4's dense formula (inside
    and outside the basis, any basis count and width)."""
    from drake_dmp.dmp import basis

    c, h = basis.centers_and_widths(n, 1.0, horizon, placement, overlap)
    x = np.exp(-np.linspace(t_lo * horizon, t_hi * horizon, samples))
    x = x[::-1] if rising else x
    w = np.random.default_rng(n).normal(size=(n, 4)) * 30
    np.testing.assert_allclose(basis.weighted_mean(x, c, h, w), basis.normalized_activations(x, c, h) @ w,
                               rtol=0, atol=1e-11)
