"""Contact: cubes rest without creeping, a closed gripper lifts a cube, the endpoint pushes one."""

import sys
from pathlib import Path

import pytest

from drake_dmp.station import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
import station_experiments as checks


@pytest.mark.parametrize("contact", ["hydroelastic_with_fallback", "point"])
def test_cubes_settle_and_stay_for_10_s(contact):
    s = load_scenario("default")
    s.plant.contact_model = contact
    r = checks.settling(s, duration=10.0)
    assert r.drift_mm < 0.5 and r.rotation_deg < 0.5
    assert r.height_error_mm < 1.0   # resting on the table top, not sunk into it


def test_closed_gripper_lifts_a_cube():
    r = checks.grasp("one_cube", lift=0.06)
    assert r.lift_mm > 50.0          # lifted >= 5 cm
    assert r.slip_mm < 3.0           # stayed in the hand
    assert r.rotation_deg < 5.0


def test_endpoint_pushes_a_cube_along_the_table():
    r = checks.push("one_cube", distance=0.15)
    assert r.pushed_mm > 80.0        # pushed >= 8 cm
    assert r.lift_mm < 2.0           # still on the table
    assert r.tilt_deg < 5.0          # upright
