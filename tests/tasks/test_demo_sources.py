"""Where demonstrations come from: teleop's defaults match simulate's, and simulate says (a warning
in the log and in --json) when a demonstration or the request does not suit the execution path."""

import json

import numpy as np
import pytest

from drake_dmp.cli import main
from drake_dmp.demonstrations.io import load_demonstration
from drake_dmp.station.scenario import load_scenario
from drake_dmp.tasks.execution import path_warnings
from drake_dmp.tasks.perturbations import Perturbation
from drake_dmp.tasks.rig import build_rig


@pytest.fixture(scope="module")
def left_demo(tmp_path_factory):
    """A short hand demonstration of the left arm on one_cube (the teleop's old defaults)."""
    path = tmp_path_factory.mktemp("tele") / "left.csv"
    assert main(["teleop", "--scenario", "one_cube", "--side", "left", "--out", str(path), "--duration", "1.0"]) == 0
    return path


def test_teleop_defaults_are_simulates_scene_and_arm(tmp_path):
    path = tmp_path / "d.csv"
    assert main(["teleop", "--out", str(path), "--duration", "0.2"]) == 0
    demo = load_demonstration(path)
    right = build_rig(load_scenario("default"), "right").endpoint_pose().translation()
    assert np.linalg.norm(demo.positions[0] - right) < 0.01


def test_simulate_warns_for_a_demo_of_the_other_arm_and_runs_phase_stop(left_demo, capsys, caplog):
    code = main(["simulate", "reach", "--demo", str(left_demo), "--phase-stop", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code in (0, 1) and out["task"] == "reach"
    (w,) = [w for w in out["warnings"] if "initial endpoint" in w]
    assert "from the right arm's initial endpoint" in w and "teleop --side right" in w
    assert any("initial endpoint" in r.getMessage() for r in caplog.records if r.levelname == "WARNING")
    assert out["sim_seconds"] > 1.0 + 1.5 + 3.0 - 0.1  # the phase-stopping run's extra 3 s


def test_simulate_placement_without_segments_warns(left_demo, capsys):
    code = main(["simulate", "push-one", "--demo", str(left_demo), "--target-xy", "0.7,-0.3", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code in (0, 1)
    assert any(".segments.json sidecar" in w and "whole-demonstration DMP" in w for w in out["warnings"])


def test_path_warnings():
    moved = Perturbation("cli", 0, target_xy=(0.7, -0.3))
    assert path_warnings("push-one", moved, None, sequenced=False, coupling=False)[0].startswith("a placement")
    assert path_warnings("pick-place", Perturbation(), None, False, False)[0].startswith("pick-place's gripper")
    # reach moves its goal with the cube: the whole DMP honours a moved cube
    assert path_warnings("reach", Perturbation("cli", 0, cubes_xy=((0.6, -0.2),)), None, False, False) == []
    (w,) = path_warnings("push-one", moved, ["segments"], sequenced=True, coupling=True)
    assert "--phase-stop" in w and "without it" in w
    assert path_warnings("push-one", Perturbation(), None, sequenced=False, coupling=True) == []
