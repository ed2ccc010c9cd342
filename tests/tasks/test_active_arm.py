"""The task arm is one of the scenario's active arms (the station drives only those)."""

import copy
import json

import numpy as np
import pytest

from drake_dmp.cli import main
from drake_dmp.errors import ScenarioError
from drake_dmp.station.scenario import load_scenario
from drake_dmp.station.validation import validate_scenario
from drake_dmp.tasks.demonstrator import check_reachable, task_arm, task_tool
from drake_dmp.tasks.operator import Waypoint
from drake_dmp.tasks.rig import build_rig
from drake_dmp.tasks.scene import scene_geometry
from drake_dmp.tasks.specs import task_waypoints


def _with_arms(name, arms):
    s = copy.deepcopy(load_scenario(name))
    s.baxter.active_arms = arms
    return validate_scenario(s)


def test_task_arm_is_an_active_arm_chosen_by_geometry_among_them():
    assert task_arm(load_scenario("default")) == "right"             # target on the right (y < 0)
    assert task_arm(_with_arms("one_cube", ["left", "right"])) == "right"
    assert task_arm(load_scenario("one_cube")) == "left"              # active_arms: [left]


def test_rig_posture_is_inside_the_joint_limits():
    from drake_dmp.tasks.rig import task_scenario

    s = load_scenario("default")
    for side in ("left", "right"):
        assert validate_scenario(task_scenario(s, side)) is not None


def test_unreachable_waypoint_is_a_scenario_error_naming_active_arms():
    scenario = load_scenario("one_cube")
    probe = build_rig(scenario, "left")
    waypoints = task_waypoints("push-one", scene_geometry(scenario), task_tool("left", probe.endpoint_pose()))
    check_reachable(probe, "push-one", waypoints)  # the shipped scene is fine
    far = Waypoint(p=(1.6, 0.2, 0.9), R=tuple(map(tuple, np.eye(3))), label="far away")
    with pytest.raises(ScenarioError, match=r"baxter\.active_arms=\['left'\]: push-one cannot be done with the left arm"
                                            r": waypoint 'far away'"):
        check_reachable(probe, "push-one", [*waypoints, far])


def test_simulate_reach_on_one_cube_uses_its_left_arm(capsys):
    code = main(["simulate", "reach", "--scenario", "one_cube", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["success"] is True
    assert out["joint_limits"]["worst_joint"].startswith("left_") and out["warnings"] == []
