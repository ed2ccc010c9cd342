"""Each LeafSystem computes exactly what the pure functions of drake_dmp.dmp compute (one formula,
one place), checked on random states with hypothesis."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from pydrake.systems.analysis import Simulator
from scipy.spatial.transform import Rotation

from drake_dmp.dmp import dynamics, rotations, so3
from drake_dmp.dmp.basis import centers_and_widths
from drake_dmp.dmp.phase import phase, phase_rate
from drake_dmp.errors import ParameterError
from drake_dmp.systems.canonical import CanonicalSystem
from drake_dmp.systems.common import TransformationDynamics
from drake_dmp.systems.forcing import ForcingTerm
from drake_dmp.systems.rotation import RotationalTransformationSystem
from drake_dmp.systems.transformation import TransformationSystem

finite = st.floats(-3.0, 3.0, allow_nan=False)
vec3 = st.lists(finite, min_size=3, max_size=3).map(np.array)
taus = st.floats(0.05, 5.0)


@given(x=st.floats(0.0, 1.0), tau=taus, alpha_x=st.floats(0.1, 5.0), error=vec3, gain=st.floats(0.0, 10.0))
def test_canonical_derivative_is_phase_rate_with_phase_stopping(x, tau, alpha_x, error, gain):
    system = CanonicalSystem(alpha_x, tau=1.0, alpha_e=gain)
    context = system.CreateDefaultContext()
    context.SetContinuousState([x])
    system.temporal_scale_port.FixValue(context, [tau])
    system.coupling_port.FixValue(context, error)
    rate = system.EvalTimeDerivatives(context).CopyToVector()[0]
    expected = phase_rate(x, tau, alpha_x) / (1.0 + gain * error @ error)
    assert rate == pytest.approx(expected, rel=1e-12, abs=1e-15)


@given(seed=st.integers(0, 2**16), x=st.floats(0.0, 1.0), goal=vec3,
       scaling=st.sampled_from(dynamics.SCALINGS))
def test_forcing_output_is_dynamics_forcing(seed, x, goal, scaling):
    rng = np.random.default_rng(seed)
    c, h = centers_and_widths(12, 1.0, 5.0)
    w = rng.normal(size=(12, 3)) * 10
    start, demo_goal = rng.normal(size=3), rng.normal(size=3)

    def terms(g):
        return dynamics.scaling_terms(scaling, start, g, start, demo_goal, np.zeros(3, bool), 100.0)

    system = ForcingTerm(w, c, h, terms, demo_goal)
    context = system.CreateDefaultContext()
    system.phase_port.FixValue(context, [x])
    system.goal_port.FixValue(context, goal)
    s, b = terms(goal)
    expected = dynamics.forcing(x, w, c, h, s, b)
    assert np.allclose(system.forcing_port.Eval(context), expected, rtol=1e-13, atol=1e-12)


def test_forcing_scaling_is_computed_once_per_goal():
    c, h = centers_and_widths(5, 1.0, 5.0)
    calls = []

    def terms(g):
        calls.append(np.array(g))
        return np.diag(g), np.zeros(2)

    system = ForcingTerm(np.ones((5, 2)), c, h, terms, [1.0, 1.0])
    context = system.CreateDefaultContext()
    system.goal_port.FixValue(context, [2.0, 3.0])
    for x in np.linspace(1.0, 0.1, 7):  # a changing phase reuses (S, b)
        system.phase_port.FixValue(context, [x])
        system.forcing_port.Eval(context)
    assert len(calls) == 1
    system.goal_port.FixValue(context, [4.0, 5.0])  # a new goal recomputes it
    system.forcing_port.Eval(context)
    assert len(calls) == 2 and np.allclose(calls[-1], [4.0, 5.0])


@given(y=vec3, v=vec3, goal=vec3, force=vec3, tau=taus)
def test_transformation_acceleration_is_dynamics_function(y, v, goal, force, tau):
    system = TransformationSystem(np.zeros(3), dynamics=TransformationDynamics(alpha_y_dot=25.0, alpha_y=4.0))
    context = system.CreateDefaultContext()
    context.SetContinuousState(np.concatenate([y, v]))
    system.goal_port.FixValue(context, goal)
    system.forcing_port.FixValue(context, force)
    system.temporal_scale_port.FixValue(context, [tau])
    derivative = system.EvalTimeDerivatives(context).CopyToVector()
    expected = dynamics.transformation_acceleration(goal - y, v, force, tau, 25.0, 4.0)
    assert np.allclose(derivative[:3], v) and np.allclose(derivative[3:], expected, rtol=1e-13, atol=1e-12)
    assert np.allclose(system.acceleration_port.Eval(context), expected, rtol=1e-13, atol=1e-12)
    # and the learner's inverse recovers the forcing from this acceleration (2.8)
    assert np.allclose(dynamics.forcing_target(goal - y, v, expected, tau, 25.0, 4.0), force, atol=1e-9)


@given(rot=vec3, goal_rot=vec3, omega=vec3, force=vec3, tau=taus, error=st.sampled_from(["matrix", "quaternion"]))
def test_rotational_acceleration_uses_the_so3_error(rot, goal_rot, omega, force, tau, error):
    r0 = Rotation.from_rotvec(rot).as_matrix()
    rg = Rotation.from_rotvec(goal_rot).as_matrix()
    system = RotationalTransformationSystem(r0, rg, error=error)
    context = system.CreateDefaultContext()
    q = rotations.matrix_to_quat(r0)
    context.SetContinuousState(np.concatenate([q, omega]))
    system.forcing_port.FixValue(context, force)
    system.temporal_scale_port.FixValue(context, [tau])
    if error == "matrix":
        gamma = so3.rotation_error(rg, r0)
    else:
        qg = rotations.matrix_to_quat(rg)
        qg = qg if qg @ q >= 0 else -qg
        gamma = so3.quat_error(qg, q)
    expected = dynamics.transformation_acceleration(gamma, omega, force, tau, 25.0, 4.0)
    derivative = system.EvalTimeDerivatives(context).CopyToVector()
    assert np.allclose(derivative[4:], expected, rtol=1e-9, atol=1e-9)
    # dq/dt is the world-frame rate: R(q + h dq) ~ exp(h [omega]x) R
    h = 1e-6
    r_step = rotations.quat_to_matrix(q + h * derivative[:4])
    assert np.allclose(r_step, Rotation.from_rotvec(h * omega).as_matrix() @ r0, atol=1e-9)
    assert np.allclose(system.rotation_matrix_port.Eval(context), r0.reshape(9), atol=1e-12)


def test_phase_stopping_slows_the_phase_as_closed_form():
    """With a constant tracking error e, x(t) = exp(-alpha_x t / (tau (1 + alpha_e |e|^2)))."""
    system = CanonicalSystem(alpha_x=1.0, tau=0.5, alpha_e=4.0)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.coupling_port.FixValue(context, [0.3, 0.0, 0.4])  # |e|^2 = 0.25: twice as slow
    simulator.AdvanceTo(1.0)
    assert system.phase_port.Eval(context)[0] == pytest.approx(float(phase(1.0, 1.0, 1.0)), rel=1e-4)


def test_leaf_systems_reject_bad_parameters():
    with pytest.raises(ParameterError, match="alpha_x"):
        CanonicalSystem(alpha_x=-1.0)
    with pytest.raises(ParameterError, match="time_step"):
        TransformationSystem(np.zeros(2), dynamics=TransformationDynamics(time_step=0.0))
    with pytest.raises(ParameterError, match="weights"):
        ForcingTerm(np.ones(3), [1.0], [1.0], lambda g: (np.eye(1), np.zeros(1)), [0.0])
    with pytest.raises(ParameterError, match="error"):
        RotationalTransformationSystem(np.eye(3), error="euler")
    system = TransformationSystem(np.zeros(1))
    context = system.CreateDefaultContext()
    system.temporal_scale_port.FixValue(context, [-1.0])
    system.forcing_port.FixValue(context, [0.0])
    with pytest.raises(ParameterError, match="temporal_scale"):
        system.acceleration_port.Eval(context)


@settings(max_examples=60, deadline=None)
@given(st.floats(5.0, 60.0), st.floats(0.5, 10.0), st.floats(0.05, 5.0), st.floats(1e-3, 0.5))
def test_fixed_step_guard_is_the_update_maps_stability(alpha_y_dot, alpha_y, tau, dt):
    """The guard refuses exactly the steps whose update (probed through ``thesis_step``) diverges."""
    k, d, _ = dynamics.affine_coefficients(tau, alpha_y_dot, alpha_y)
    columns = []
    for e, u in ((1.0, 0.0), (0.0, 1.0)):  # the state (g - y, dt v) of one step, column by column
        y, v = dynamics.thesis_step(-e, u / dt, k * e - d * u / dt, dt)
        columns.append([-y, dt * v])
    radius = max(abs(np.linalg.eigvals(np.array(columns).T)))
    assume(abs(radius - 1.0) > 1e-9)
    stable = radius < 1.0
    try:
        params = TransformationDynamics(alpha_y_dot, alpha_y, tau, dt)
        TransformationSystem(np.zeros(1), dynamics=params)
        RotationalTransformationSystem(np.eye(3), dynamics=params)
        refused = False
    except ParameterError as exc:
        assert "time_step" in str(exc)
        refused = True
    assert refused != stable, (radius, d * dt, k * dt * dt)
