"""The DMP Diagram's interface: names, ports, spatial outputs, goals changed while running."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from scipy.spatial.transform import Rotation

from drake_dmp.dmp import rotations, so3
from drake_dmp.errors import ParameterError
from drake_dmp.systems.builder import build_dmp_diagram

OUTPUTS = {"dmp.pose", "dmp.spatial_velocity", "dmp.phase", "dmp.position", "dmp.velocity",
           "dmp.acceleration", "dmp.quaternion", "dmp.rotation_matrix", "dmp.euler_zyx",
           "dmp.angular_velocity"}


def port_names(diagram):
    inputs = {diagram.get_input_port(i).get_name() for i in range(diagram.num_input_ports())}
    outputs = {diagram.get_output_port(i).get_name() for i in range(diagram.num_output_ports())}
    return inputs, outputs


def simulator_for(diagram, accuracy=1e-7):
    simulator = Simulator(diagram)
    ApplySimulatorConfig(SimulatorConfig(accuracy=accuracy), simulator)
    return simulator


@pytest.mark.parametrize("kind", ["matrix", "quaternion", "axes"])
def test_port_and_system_names(fitted, kind):
    model = fitted(kind)
    diagram = build_dmp_diagram(model, goal_port=True)
    inputs, outputs = port_names(diagram)
    assert outputs == OUTPUTS
    assert inputs == {"dmp.temporal_scale", "dmp.coupling", "dmp.coupling_acceleration", "dmp.goal",
                      "dmp.goal_orientation"}
    assert diagram.get_name() == "dmp"
    names = [s.get_name() for s in diagram.GetSystems()]
    assert len(set(names)) == len(names) and not any(n.startswith("drake/") for n in names)
    assert {"canonical", "translation.forcing", "translation.transformation", "pose"} <= set(names)
    assert build_dmp_diagram(model).num_input_ports() == 3  # goals only on request


def test_translation_only_and_orientation_only_models(fitted):
    full = fitted("matrix")
    from dataclasses import replace

    translation_only = replace(full, orientation=None)
    _, outputs = port_names(build_dmp_diagram(translation_only))
    assert outputs == OUTPUTS - {"dmp.quaternion", "dmp.rotation_matrix", "dmp.euler_zyx", "dmp.angular_velocity"}
    diagram = build_dmp_diagram(translation_only)
    context = diagram.CreateDefaultContext()
    pose = diagram.GetOutputPort("dmp.pose").Eval(context)
    assert np.allclose(pose.rotation().matrix(), np.eye(3))  # identity without an orientation DMP
    orientation_only = replace(full, translation=None)
    diagram = build_dmp_diagram(orientation_only)
    context = diagram.CreateDefaultContext()
    pose = diagram.GetOutputPort("dmp.pose").Eval(context)
    assert np.allclose(pose.translation(), 0.0)
    assert np.allclose(pose.rotation().matrix(), full.orientation.start, atol=1e-12)


def test_pose_and_spatial_velocity_match_the_vector_outputs(fitted):
    model = fitted("matrix")
    diagram = build_dmp_diagram(model)
    simulator = simulator_for(diagram, 1e-5)
    simulator.AdvanceTo(0.3 * model.duration)
    context = simulator.get_context()
    pose = diagram.GetOutputPort("dmp.pose").Eval(context)
    velocity = diagram.GetOutputPort("dmp.spatial_velocity").Eval(context)
    assert isinstance(pose, RigidTransform) and isinstance(velocity, SpatialVelocity)
    assert np.allclose(pose.translation(), diagram.GetOutputPort("dmp.position").Eval(context))
    r = diagram.GetOutputPort("dmp.rotation_matrix").Eval(context).reshape(3, 3)
    assert np.allclose(pose.rotation().matrix(), r, atol=1e-12)
    assert rotations.orthonormality_error(r) < 1e-9
    assert np.allclose(velocity.translational(), diagram.GetOutputPort("dmp.velocity").Eval(context))
    assert np.allclose(velocity.rotational(), diagram.GetOutputPort("dmp.angular_velocity").Eval(context))
    euler = diagram.GetOutputPort("dmp.euler_zyx").Eval(context)
    assert np.allclose(Rotation.from_euler("ZYX", euler).as_matrix(), r, atol=1e-12)


def test_subset_of_position_columns_fills_the_pose():
    from drake_dmp.dmp.model import Basis, DmpModel, Gains, TranslationDmp

    gains = Gains()
    planar = TranslationDmp(("x", "z"), gains, Basis.make(5, 1.0, 5.0), np.zeros((5, 2)),
                            np.array([0.1, 0.2]), np.array([0.5, 0.9]), "per_axis", np.zeros(2, bool))
    model = DmpModel(1.0, 5.0, 11, planar, None)
    diagram = build_dmp_diagram(model, fixed_position=(7.0, 8.0, 9.0))
    pose = diagram.GetOutputPort("dmp.pose").Eval(diagram.CreateDefaultContext())
    assert np.allclose(pose.translation(), [0.1, 8.0, 0.2])


@pytest.mark.parametrize("kind", ["matrix", "axes"])
def test_goal_changed_while_running_is_reached(fitted, kind):
    model = fitted(kind)
    diagram = build_dmp_diagram(model, goal_port=True)
    simulator = simulator_for(diagram, 1e-5)
    context = simulator.get_mutable_context()
    goal_port, orientation_port = diagram.GetInputPort("dmp.goal"), diagram.GetInputPort("dmp.goal_orientation")
    goal_port.FixValue(context, model.translation.goal)
    orientation_port.FixValue(context, rotations.matrix_to_quat(model.orientation.goal))
    simulator.AdvanceTo(0.4 * model.duration)
    new_goal = model.translation.goal + np.array([0.3, -0.2, 0.1])
    new_rotation = Rotation.from_rotvec([0.2, 0.1, -0.3]).as_matrix() @ model.orientation.goal
    goal_port.FixValue(context, new_goal)
    orientation_port.FixValue(context, rotations.matrix_to_quat(new_rotation))
    simulator.AdvanceTo(2.5 * model.duration)  # the forcing has died out: the spring holds the goal
    position = diagram.GetOutputPort("dmp.position").Eval(context)
    rotation = diagram.GetOutputPort("dmp.rotation_matrix").Eval(context).reshape(3, 3)
    assert np.abs(position - new_goal).max() < 1e-3
    assert np.linalg.norm(so3.rotation_error(new_rotation, rotation)) < 1e-3


def test_phase_stopping_input_holds_the_movement(fitted):
    """A large tracking error on dmp.coupling nearly freezes the phase (Ijspeert et al. 2013)."""
    model = fitted("matrix")
    free = build_dmp_diagram(model, phase_stop_gain=100.0)
    held = build_dmp_diagram(model, phase_stop_gain=100.0)
    phases = []
    for diagram, error in ((free, [0.0, 0.0, 0.0]), (held, [0.1, 0.0, 0.0])):
        simulator = simulator_for(diagram, 1e-5)
        diagram.GetInputPort("dmp.coupling").FixValue(simulator.get_mutable_context(), error)
        simulator.AdvanceTo(0.5 * model.duration)
        phases.append(diagram.GetOutputPort("dmp.phase").Eval(simulator.get_context())[0])
    # tau' = 2 tau with |e|^2 = 0.01, alpha_e = 100: half the canonical time has elapsed
    assert phases[0] == pytest.approx(np.exp(-0.5 * model.phase_horizon), rel=1e-4)
    assert phases[1] == pytest.approx(np.exp(-0.25 * model.phase_horizon), rel=1e-4)


def test_builder_rejects_bad_arguments(fitted):
    model = fitted("matrix")
    with pytest.raises(ParameterError, match="start"):
        build_dmp_diagram(model, start=[1.0, 2.0])
    with pytest.raises(ParameterError, match="goal"):
        build_dmp_diagram(model, goal=[np.nan, 0.0, 0.0])
    with pytest.raises(ParameterError, match="goal_orientation"):
        build_dmp_diagram(model, goal_orientation=np.ones((3, 3)))
    with pytest.raises(ParameterError, match="goal_orientation"):
        build_dmp_diagram(model, goal_orientation=[0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ParameterError, match="duration"):
        build_dmp_diagram(model, duration=0.0)
    with pytest.raises(ParameterError, match="columns"):
        from drake_dmp.systems.pose import PoseAssembler
        PoseAssembler(("x", "q"))
