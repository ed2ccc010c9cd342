"""The reach table used by the scenario validation agrees with a fresh reach study (station IK)."""

import numpy as np
import pytest

from drake_dmp.station import workspace
from drake_dmp.station.reach import March, max_reach, study_plant


@pytest.fixture(scope="module")
def plant():
    return study_plant()


@pytest.mark.parametrize("bearing, below", [(0.0, 0.15), (-60.0, 0.25), (45.0, 0.05)])
def test_tabulated_reach_is_the_measured_one(plant, bearing, below):
    p, baxter, q0 = plant
    measured = max_reach(p, baxter, q0, "left", bearing, 0.93 - below, March(r_start=0.6))
    assert measured == pytest.approx(workspace.reach_radius("left", bearing, below), abs=0.011)


def test_right_arm_is_the_mirror_image(plant):
    p, baxter, q0 = plant
    assert max_reach(p, baxter, q0, "right", -15.0, 0.78, March(r_start=0.6)) == pytest.approx(
        workspace.reach_radius("right", -15.0, 0.15), abs=0.011)


def test_table_far_edge_is_out_of_reach_and_the_shipped_scene_inside():
    from drake_dmp.station import load_scenario

    s = load_scenario("default")
    z = s.table.height + 0.0225
    edge = [s.table.xy[0] + 0.5 * s.table.size[0], 0.0]
    assert max(workspace.reach_margin(a, edge, z, 0.93) for a in ("left", "right")) < -0.1
    for c in s.cubes:
        assert max(workspace.reach_margin(a, c.xy, z, 0.93) for a in ("left", "right")) > 0.05
    assert np.isclose(workspace.reach_radius("left", 0.0, 0.15), 0.79)
