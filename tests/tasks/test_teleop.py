"""The Meshcat teleoperation recorder, driven from code as a person would drive it in the browser.

Sliders are set with ``Meshcat.SetSliderValue``; button clicks and gamepad states arrive the way the
browser sends them, as msgpack websocket messages (``Meshcat._InjectWebsocketMessage``, the hook
Drake's own Meshcat tests use).  Simulations run without real-time pacing.
"""

from __future__ import annotations

import msgpack
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydrake.geometry import StartMeshcat
from pydrake.math import RigidTransform, RollPitchYaw

import drake_dmp
from drake_dmp.demonstrations.io import load_demonstration
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.errors import ParameterError
from drake_dmp.tasks.teleop import POSE_AXES, TeleopConfig, TeleopRecorder

FAST = TeleopConfig(target_realtime_rate=0.0)


def click(meshcat, name: str) -> None:
    meshcat._InjectWebsocketMessage(msgpack.packb({"type": "button", "name": name}))


def gamepad(meshcat, axes, pressed=()) -> None:
    buttons = [1.0 if i in pressed else 0.0 for i in range(17)]
    message = {"type": "gamepad", "name": "", "gamepad": {"index": 0, "button_values": buttons, "axes": list(axes)}}
    meshcat._InjectWebsocketMessage(msgpack.packb(message))


@pytest.fixture
def recorder():
    rec = TeleopRecorder("one_cube", FAST, meshcat=StartMeshcat())  # a fresh Meshcat: no gamepad yet
    yield rec
    rec.close()


def slider_pose(rec) -> RigidTransform:
    v = {a: rec.meshcat.GetSliderValue(rec.slider_names[a]) for a in POSE_AXES}
    return RigidTransform(RollPitchYaw(v["roll"], v["pitch"], v["yaw"]), [v["x"], v["y"], v["z"]])


def test_recording_follows_the_sliders_and_is_a_demonstration(recorder, tmp_path):
    m, names = recorder.meshcat, recorder.slider_names
    for axis, delta in {"x": 0.05, "y": -0.15, "z": 0.10, "yaw": 0.3, "pitch": -0.1}.items():
        m.SetSliderValue(names[axis], m.GetSliderValue(names[axis]) + delta)
    click(m, recorder.toggle_button)  # the G key: close the open gripper
    commanded = slider_pose(recorder)

    result = recorder.record(duration=3.0, path=tmp_path / "teleop.csv")

    demo = result.demo
    assert isinstance(demo, Demonstration) and result.stopped_by == "duration"
    assert len(demo.t) == 61 and demo.t[0] == 0.0
    np.testing.assert_allclose(np.diff(demo.t), 0.05, atol=1e-12)
    np.testing.assert_allclose(result.targets[-1], commanded.GetAsMatrix4(), atol=1e-12)
    assert result.gripper[0] == recorder.gap_range[1] and result.gripper[-1] < recorder.gap_range[0] + FAST.gripper_step
    # The executed endpoint starts where the arm was, moves, and settles on the slider pose.
    p_err, a_err = result.tracking_error()
    assert p_err[0] > 0.15 and np.max(p_err[-20:]) < 2e-3 and np.degrees(np.max(a_err[-20:])) < 0.5
    assert result.ik_status.shape[1] == 8 and not np.any(result.ik("unreachable"))
    # The file round-trips and the learner accepts the recording.
    loaded = load_demonstration(tmp_path / "teleop.csv")
    np.testing.assert_allclose(loaded.positions, demo.positions, atol=1e-9)
    model = drake_dmp.fit(demo, n_basis=30)
    traj = model.rollout()
    np.testing.assert_allclose(traj.positions[-1], demo.positions[-1], atol=5e-3)


def test_sliders_start_at_the_measured_endpoint_and_take_a_pose():
    from drake_dmp.station.scenario import load_scenario

    q = np.array([0.3, -0.3, 0.1, 1.0, 0.0, 0.9, 0.2])  # within the sliders' range around neutral's endpoint
    scenario = load_scenario("one_cube", overrides="baxter: {initial_pose: neutral}")
    rec = TeleopRecorder(scenario, FAST, meshcat=StartMeshcat(), arm_q={"left": q})
    try:
        scenario_start = rec.station.initial_endpoint_pose("left").translation()
        assert np.linalg.norm(rec.endpoint().translation() - scenario_start) > 0.05  # arm_q is elsewhere
        held = rec.record(duration=0.5)
        p_err, a_err = held.tracking_error()
        assert np.max(p_err) < 2e-3 and np.max(a_err) < 0.01  # only the slider rounding: no jump
        X = RigidTransform(RollPitchYaw(np.pi, 0.2, -2.0), held.demo.positions[-1] + [0.0, -0.05, -0.05])
        rec.set_target(X)
        moved = rec.record(duration=2.0)
        p_err, a_err = moved.tracking_error()
        assert np.linalg.norm(moved.targets[-1][:3, 3] - X.translation()) <= 1e-3
        assert p_err[-1] < 1e-3 and a_err[-1] < 1e-3
    finally:
        rec.close()


def test_keys_gamepad_and_buttons(recorder):
    m = recorder.meshcat
    # No gamepad connected: a short recording holds the target still.
    still = recorder.record(duration=0.5)
    np.testing.assert_allclose(still.targets, still.targets[:1].repeat(len(still.targets), 0), atol=0)
    # Arrow/page keys are buttons: three presses of Up (+x), two of PageDown (-z), one poll.
    start = recorder.target().translation()
    buttons = {axis_dir: name for name, axis_dir in recorder.nudge_buttons.items()}
    for _ in range(3):
        click(m, buttons[("x", 1.0)])
    for _ in range(2):
        click(m, buttons[("z", -1.0)])
    recorder.record(duration=0.1)
    np.testing.assert_allclose(recorder.target().translation() - start,
                               [3 * FAST.position_step, 0.0, -2 * FAST.position_step], atol=1e-9)
    start = recorder.target().translation()

    def press(rec, k):
        if k == 0:
            gamepad(m, [1.0, 0.0, 0.0, 0.0])  # left stick full right: -y at gamepad_speed
        elif k == 20:
            gamepad(m, [0.0, 0.0, 0.0, 0.0])
            click(m, rec.stop_button)

    moved = recorder.record(on_sample=press)
    assert moved.stopped_by == "button" and len(moved.demo.t) == 21
    delta = recorder.target().translation() - start
    expected = -FAST.gamepad_speed * 20 * FAST.sample_period  # 20 polls of 50 ms
    assert delta[1] == pytest.approx(expected, abs=FAST.position_step)
    assert abs(delta[0]) < 1e-9 and abs(delta[2]) < 1e-9
    y = moved.demo.positions[:, 1]
    assert y[-1] < y[0] - 0.05 and np.all(np.diff(y[2:]) < 0)  # the arm follows, monotonically

    # The gamepad's start button (9) stops too.
    stopped = recorder.record(on_sample=lambda rec, k: k == 4 and gamepad(m, [0.0] * 4, pressed={9}))
    assert stopped.stopped_by == "gamepad" and len(stopped.demo.t) == 5


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(deltas=st.lists(st.floats(-0.004, 0.004), min_size=1, max_size=40))
def test_nudges_add_up_despite_slider_rounding(recorder, deltas):
    """Sub-step gamepad increments are carried over: the slider ends within one step of the sum."""
    name = recorder.slider_names["z"]
    z0 = recorder.meshcat.SetSliderValue(name, 0.9)
    recorder._residual["z"] = 0.0
    for d in deltas:
        recorder._nudge("z", d)
    assert abs(recorder.meshcat.GetSliderValue(name) - (z0 + sum(deltas))) <= FAST.position_step / 2 + 1e-12


def test_errors_name_field_and_value(recorder):
    with pytest.raises(ParameterError, match="side='right'"):
        TeleopRecorder("one_cube", TeleopConfig(side="right"), meshcat=recorder.meshcat)
    with pytest.raises(ParameterError, match="sample_period=0.0123"):
        TeleopRecorder("one_cube", TeleopConfig(sample_period=0.0123), meshcat=recorder.meshcat)
    with pytest.raises(ParameterError, match="duration=0.05"):
        recorder.record(duration=0.05)


def test_command_line_entry_records_a_file(tmp_path, capsys):
    from drake_dmp.cli import main

    out = tmp_path / "teleop.npz"
    html = tmp_path / "teleop.html"
    assert main(["-v", "teleop", "--out", str(out), "--duration", "0.5", "--html", str(html)]) == 0
    demo = load_demonstration(out)
    assert len(demo.t) == 11 and demo.orientations.shape == (11, 3, 3)
    assert (tmp_path / "teleop.html").stat().st_size > 10_000
    assert "wrote" in capsys.readouterr().out


def test_the_view_shows_the_recordings_state_and_its_growing_path(recorder, tmp_path, monkeypatch):
    from drake_dmp.station.visualization import CAPTION
    from drake_dmp.tasks.teleop import PATH, teleop_caption

    states, show = [], recorder.show_state
    monkeypatch.setattr(recorder, "show_state", lambda state: (states.append(state), show(state)))
    m = recorder.meshcat
    m.SetSliderValue(recorder.slider_names["y"], m.GetSliderValue(recorder.slider_names["y"]) - 0.1)
    drawn = []
    recorder.record(duration=2.0, path=tmp_path / "teleop.csv",
                    on_sample=lambda rec, k: drawn.append(m.HasPath(f"{PATH}/001")))
    assert len(states) == 2 and states[0].startswith("recording ...")  # shown when the state changes
    assert states[-1] == f"stopped by duration after 2.00 s, 41 samples: saved {tmp_path / 'teleop.csv'}"
    assert m.HasPath(CAPTION) and m.HasPath(f"{PATH}/000") and m.HasPath(f"{PATH}/001")  # still pieces: none
    assert not drawn[0] and drawn[-2]  # the path grew during the recording, not only once it ended
    title, lines = teleop_caption(recorder.scene, "left", states[-1])
    assert title == "teleop: left arm, scene one_cube (red cube)" and lines[-1] == states[-1]
    assert any("W/S" in line for line in lines) and any("Escape" in line for line in lines)
