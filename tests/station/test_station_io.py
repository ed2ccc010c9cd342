"""Station ports and handle, Meshcat replay written headless, logs to CSV."""

import base64
import re

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_dmp.station import add_station, build_station, build_station_with_handle, load_scenario
from drake_dmp.station.logs import add_station_logger, pose_rows
from drake_dmp.station.visualization import save_recording, start_meshcat, start_recording


def test_exported_port_names():
    diagram = build_station("default")
    inputs = {diagram.get_input_port(i).get_name() for i in range(diagram.num_input_ports())}
    outputs = {diagram.get_output_port(i).get_name() for i in range(diagram.num_output_ports())}
    assert inputs == {f"baxter.{s}.{p}" for s in ("left", "right") for p in ("X_WE_desired", "gripper_width")}
    for name in ("baxter.state", "baxter.left.X_WE", "baxter.right.X_WE", "baxter.left.ik_status",
                 "baxter.left.q_command", "cube.red.X_WC", "cube.blue.X_WC", "contact_results", "query_object"):
        assert name in outputs
    assert diagram.get_name() == "station"


def test_one_arm_scenario_has_inputs_for_active_arm_only():
    diagram = build_station("one_cube")
    inputs = {diagram.get_input_port(i).get_name() for i in range(diagram.num_input_ports())}
    assert "baxter.left.X_WE_desired" in inputs and "baxter.right.X_WE_desired" not in inputs


def test_measured_endpoint_matches_plant_kinematics():
    diagram, st = build_station_with_handle("default")
    context = diagram.CreateDefaultContext()
    st.set_initial_conditions(context)
    plant_context = st.plant.GetMyContextFromRoot(context)
    for side in ("left", "right"):
        X_port = diagram.GetOutputPort(f"baxter.{side}.X_WE").Eval(context)
        X_plant = st.baxter.gripper_frame(side).CalcPoseInWorld(plant_context)
        assert np.allclose(X_port.GetAsMatrix4(), X_plant.GetAsMatrix4(), atol=1e-12)
    # the default scene starts in the ready pose; in the neutral pose, the facts sheet's endpoint (section 6.2)
    assert st.scenario.baxter.initial_pose == "ready"
    _, neutral = build_station_with_handle(load_scenario("default", overrides="baxter: {initial_pose: neutral}"))
    assert np.allclose(neutral.initial_endpoint_pose("left").translation(), [0.64626, 0.84126, 0.99262], atol=1e-5)


def test_meshcat_replay_and_csv_logs(tmp_path):
    scenario = load_scenario("one_cube")
    meshcat = start_meshcat()
    builder = DiagramBuilder()
    st = add_station(builder, scenario, meshcat=meshcat)
    logger = add_station_logger(builder, st, rate_hz=20.0)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    st.set_initial_conditions(simulator.get_mutable_context())
    start_recording(meshcat)
    simulator.AdvanceTo(0.5)
    html = save_recording(meshcat, tmp_path / "replay.html")
    text = html.read_text()
    assert text.lstrip().lower().startswith("<!doctype html") or "<html" in text[:500].lower()
    # the scene and the animation are embedded as base64 msgpack commands: decode and look inside
    blobs = b"".join(base64.b64decode(b) for b in re.findall(r"base64,([A-Za-z0-9+/=]+)", text))
    assert b"table_top" in blobs and b"cube_red" in blobs and b"set_animation" in blobs
    log = logger.log()
    assert np.allclose(np.diff(log.t), 0.05)
    assert log.q.shape == (len(log.t), 19) and pose_rows(log.cubes["red"]).shape == (len(log.t), 7)
    path = log.to_csv(tmp_path / "log.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header[0] == "t" and "left_E_x" in header and "q_left_s0" in header and "cube_red_qw" in header
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (len(log.t), len(header))
    assert np.allclose(data[:, header.index("cube_red_z")], scenario.cube_center_z(scenario.cubes[0]), atol=1e-3)


def test_diff_ik_limits_are_explicit_and_hold_the_other_joints():
    from drake_dmp.station import controllers as ctl

    s = load_scenario("default")
    plant, baxter = ctl.make_controller_plant(s)
    q0 = ctl.full_positions(baxter, ctl.initial_arm_positions(s, baxter), {"left": 0.05, "right": 0.05})
    params = ctl.diff_ik_parameters(plant, baxter, "left", s.control, q0)
    lower, upper = params.get_joint_position_limits()
    v_lo, v_hi = params.get_joint_velocity_limits()
    arm = baxter.arm_position_indices("left")
    sheet_lo, sheet_hi = baxter.position_limits("left")
    assert np.allclose(lower[arm], sheet_lo) and np.allclose(upper[arm], sheet_hi)
    assert np.allclose(v_hi[arm], s.control.velocity_limit_scale * baxter.velocity_limits("left"))
    others = np.setdiff1d(np.arange(plant.num_velocities()), baxter.arm_velocity_indices("left"))
    assert np.all(v_lo[others] == 0) and np.all(v_hi[others] == 0)


def test_desired_state_reaches_every_actuator_in_its_order():
    from drake_dmp.station import controllers as ctl

    _, st = build_station_with_handle("default")
    S = ctl.desired_state_selector(st.plant, st.baxter, st.controller_plant)
    rng = np.random.default_rng(0)
    x = rng.normal(size=S.shape[1])
    xd = S @ x
    nq = st.controller_plant.num_positions()
    actuators = [st.plant.get_joint_actuator(i) for i in st.plant.GetJointActuatorIndices(st.baxter.model_instance)]
    for k, a in enumerate(actuators):
        j = st.controller_plant.GetJointByName(a.joint().name())
        assert xd[k] == x[j.position_start()] and xd[len(actuators) + k] == x[nq + j.velocity_start()]
    assert len(actuators) == 17   # 14 arm joints, head pan, one finger per hand


def test_initial_conditions_outside_the_limits_are_typed_errors():
    import pytest

    from drake_dmp.errors import ParameterError
    from drake_dmp.station.harness import StationHarness

    with pytest.raises(ParameterError, match=r"^arm_q\['left'\]\[1\]=5\.0: left_s1 must be in"):
        StationHarness.make("one_cube", arm_q={"left": [0, 5, 0, 0, 0, 0, 0]})
    with pytest.raises(ParameterError, match=r"^gripper_widths\['right'\]=0\.15"):
        StationHarness.make("one_cube", gripper_widths={"right": 0.15})


def test_out_of_range_gripper_command_is_clipped_and_reported_once(caplog):
    import logging

    from drake_dmp.station.harness import StationHarness

    run = StationHarness.make("one_cube")
    st = run.station
    assert st.gripper_closed("left") < st.gripper_open("left") < 0.06
    finger = st.controller_baxter.joint("l_gripper_l_finger_joint").position_start()
    with caplog.at_level(logging.WARNING, logger="drake_dmp.station.controllers"):
        run.fix("baxter.left.gripper_width", [1.0])
        run.advance(0.3)
        run.advance(0.4)
    assert sum("outside the jaw range" in r.getMessage() for r in caplog.records) == 1
    assert abs(run.out("baxter.state")[finger] - st.controller_baxter.finger_stroke) < 1e-3   # fully open
