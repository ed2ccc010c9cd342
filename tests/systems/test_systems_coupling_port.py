"""The DMP Diagram's ``dmp.coupling_acceleration`` input: in every time mode, an acceleration added
to the position's ``dv/dt`` (zero while unconnected), without feedthrough to the position/velocity."""

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from scipy.linalg import expm

from drake_dmp.dmp.dynamics import affine_coefficients
from drake_dmp.systems.builder import build_dmp_diagram

PORT = "dmp.coupling_acceleration"
MODES = {"continuous": {}, "thesis": {"time_step": 0.002}, "exact": {"time_step": 0.002, "step": "exact"},
         "exact goal input": {"time_step": 0.002, "step": "exact", "goal_port": True}}
COUPLING = np.array([0.3, -0.2, 0.5])
END = 0.5


def _end_state(diagram, coupling=None):
    simulator = Simulator(diagram)
    if diagram.time_step is None:
        ApplySimulatorConfig(SimulatorConfig(accuracy=1e-9, max_step_size=0.01), simulator)
    context = simulator.get_mutable_context()
    if coupling is not None:
        diagram.GetInputPort(PORT).FixValue(context, coupling)
    if diagram.HasInputPort("dmp.goal"):
        diagram.GetInputPort("dmp.goal").FixValue(context, diagram.model.translation.goal)
    if diagram.HasInputPort("dmp.goal_orientation"):
        from pydrake.math import RotationMatrix
        q = RotationMatrix(diagram.model.orientation.goal).ToQuaternion().wxyz()
        diagram.GetInputPort("dmp.goal_orientation").FixValue(context, q)
    simulator.AdvanceTo(END)
    return (diagram.GetOutputPort("dmp.position").Eval(context), diagram.GetOutputPort("dmp.velocity").Eval(context),
            diagram.GetOutputPort("dmp.acceleration").Eval(context))


def _response(diagram, coupling, t):
    """``(e, de)`` of ``e'' = -k e - d e' + c`` from rest: the coupling's share of a linear system."""
    gains = diagram.model.translation.gains
    k, d, _ = affine_coefficients(diagram.tau, gains.alpha_y_dot, gains.alpha_y)
    m = np.array([[0.0, 1.0, 0.0], [-k, -d, 1.0], [0.0, 0.0, 0.0]])
    e = expm(m * t)[:2, 2]
    return e[0] * coupling, e[1] * coupling


@pytest.mark.parametrize("mode", MODES)
def test_coupling_acceleration_adds_to_the_position_dynamics(fitted, mode):
    """A constant coupling's effect is the spring-damper's response to it (the system is linear);
    unconnected, the port is zero: the Diagram gives what it gave without the port."""
    model = fitted("axes")
    diagram = build_dmp_diagram(model, **MODES[mode])
    assert diagram.GetInputPort(PORT).size() == 3
    y0, v0, a0 = _end_state(diagram)
    y1, v1, a1 = _end_state(diagram, COUPLING)
    assert np.allclose(_end_state(diagram, np.zeros(3))[0], y0, atol=1e-12, rtol=0)
    e, de = _response(diagram, COUPLING, END)
    tol = {"continuous": 1e-6, "thesis": 2e-3 * np.abs(e).max()}.get(mode, 1e-10)
    assert np.abs((y1 - y0) - e).max() < tol
    assert np.abs((v1 - v0) - de).max() < max(tol, 1e-9) * 50
    gains = model.translation.gains
    k, d, _ = affine_coefficients(diagram.tau, gains.alpha_y_dot, gains.alpha_y)
    assert np.abs((a1 - a0) - (-k * (y1 - y0) - d * (v1 - v0) + COUPLING)).max() < 1e-8


@pytest.mark.parametrize("mode", MODES)
def test_no_feedthrough_from_the_coupling_to_position_and_velocity(fitted, mode):
    """A system computing the coupling from the plant's state can close the loop without an
    algebraic loop: the position and velocity outputs depend on the DMP's state only."""
    diagram = build_dmp_diagram(fitted("axes"), **MODES[mode])
    port = diagram.GetInputPort(PORT).get_index()
    for name in ("dmp.position", "dmp.velocity", "dmp.pose", "dmp.spatial_velocity"):
        assert not diagram.HasDirectFeedthrough(port, diagram.GetOutputPort(name).get_index()), name
    assert diagram.HasDirectFeedthrough(port, diagram.GetOutputPort("dmp.acceleration").get_index())


def test_translation_free_models_have_no_coupling_port(fitted):
    from dataclasses import replace

    diagram = build_dmp_diagram(replace(fitted("axes"), translation=None), time_step=0.01, step="exact")
    assert not diagram.HasInputPort(PORT)
