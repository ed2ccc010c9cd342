"""``CoupledPoseSource``: planned segment DMPs plus their transformation system's response to a
coupling acceleration (no contact simulation: the source alone in a Diagram)."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.dmp.dynamics import affine_coefficients
from drake_dmp.dmp.learn import fit
from drake_dmp.dmp.phase import tau_for
from drake_dmp.tasks.control import CoupledPoseSource, PoseSource

DT = 0.005


@pytest.fixture(scope="module")
def plan():
    """Two segments (1.5 s and 2.5 s) of a smooth reach, as ``plan_sequence`` would join them."""
    t = np.linspace(0.0, 4.0, 81)
    s = 0.5 - 0.5 * np.cos(np.pi * t / 4.0)
    p = np.column_stack([0.5 + 0.2 * s, -0.3 + 0.1 * s, 1.0 - 0.15 * s])
    R = np.repeat(np.eye(3)[None], len(t), axis=0)
    model = fit(Demonstration(t, positions=p, orientations=R, name="reach"), n_basis=10, rotation_basis=10)
    parts = [(0.0, model.translation, tau_for(1.5, model.phase_horizon)),
             (1.5, model.translation, tau_for(2.5, model.phase_horizon))]
    return t, p, R, parts


def _run(source, until: float, coupling=None):
    builder = DiagramBuilder()
    builder.AddSystem(source)
    if coupling is not None:
        c = builder.AddSystem(ConstantVectorSource(np.asarray(coupling, dtype=float)))
        builder.Connect(c.get_output_port(), source.GetInputPort("dmp.coupling_acceleration"))
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.AdvanceTo(until)
    ctx = source.GetMyContextFromRoot(sim.get_context())
    return (source.GetOutputPort("X_WE").Eval(ctx).translation(),
            source.GetOutputPort("dmp.velocity").Eval(ctx))


def test_unconnected_it_is_the_plan(plan):
    t, p, R, parts = plan
    for until in (0.0, 0.73, 2.2, 4.0, 6.0):
        coupled, _ = _run(CoupledPoseSource(t, p, R, parts, DT), until)
        plain = PoseSource(t, p, R)
        ctx = plain.CreateDefaultContext()
        ctx.SetTime(until)
        np.testing.assert_array_equal(coupled, plain.get_output_port().Eval(ctx).translation())


def test_a_held_coupling_settles_at_the_springs_deflection_and_the_plan_keeps_its_velocity(plan):
    t, p, R, parts = plan
    c = np.array([0.4, -0.2, 0.1])
    _, part, tau = parts[-1]
    k, _, _ = affine_coefficients(tau, part.gains.alpha_y_dot, part.gains.alpha_y)
    position, velocity = _run(CoupledPoseSource(t, p, R, parts, DT), 12.0, c)
    np.testing.assert_allclose(position - p[-1], c / k, atol=1e-7)  # a = k (g - y) + c = 0
    _, plain_velocity = _run(CoupledPoseSource(t, p, R, parts, DT), 12.0)
    np.testing.assert_allclose(velocity, plain_velocity, atol=1e-7)


def test_the_velocity_output_is_the_rate_of_the_position_output(plan):
    t, p, R, parts = plan
    c = np.array([1.0, 0.5, -0.5])
    samples = [_run(CoupledPoseSource(t, p, R, parts, DT), when, c) for when in (1.20, 1.20 + 20 * DT)]
    rate = (samples[1][0] - samples[0][0]) / (20 * DT)
    mean_velocity = 0.5 * (samples[0][1] + samples[1][1])
    assert np.linalg.norm(rate - mean_velocity) < 0.02 * np.linalg.norm(rate)
