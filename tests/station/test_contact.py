"""Contact: cubes rest without creeping, a closed gripper lifts a cube, the endpoint pushes one."""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from drake_dmp.station.ik import solve_arm_ik
from drake_dmp.station.run import R_WE_DOWN as R_DOWN
from drake_dmp.station.run import StationRun


def make_run(scenario, arm_q=None, **overrides):
    from drake_dmp.station import load_scenario

    s = load_scenario(scenario)
    for path, value in overrides.items():
        section, field = path.split("__")
        setattr(getattr(s, section), field, value)
    return StationRun.make(s, arm_q=arm_q)


def _angle_deg(Xa: RigidTransform, Xb: RigidTransform) -> float:
    return float(np.degrees(Xa.rotation().InvertAndCompose(Xb.rotation()).ToAngleAxis().angle()))


@pytest.mark.parametrize("contact", ["hydroelastic", "point"])
def test_cubes_settle_and_stay_for_10_s(contact):
    run = make_run("default", plant__contact_model=contact)
    run.advance(0.5)
    start = {c.name: run.out(f"cube.{c.name}.X_WC") for c in run.station.scenario.cubes}
    run.advance(10.5)
    for name, X0 in start.items():
        X1 = run.out(f"cube.{name}.X_WC")
        assert np.linalg.norm(X1.translation() - X0.translation()) < 0.5e-3
        assert _angle_deg(X0, X1) < 0.5
        # resting on the table top, not sunk into it
        assert abs(X1.translation()[2] - run.station.scenario.cube_center_z(run.station.scenario.cube(name))) < 1e-3


def _grasp_start(scenario="one_cube", side="left", dz=0.018):
    """The left gripper open around the red cube, fingers 1.8 cm above the table."""
    from drake_dmp.station import build_station_with_handle, load_scenario

    s = load_scenario(scenario)
    cube = s.cubes[0]
    p = np.array([cube.xy[0], cube.xy[1], s.table.height + dz])
    _, probe = build_station_with_handle(s)
    q = solve_arm_ik(probe, side, RigidTransform(R_DOWN, p))
    return make_run(s, arm_q={side: q}), p


def test_closed_gripper_lifts_a_cube():
    run, p = _grasp_start()
    run.fix("baxter.left.X_WE_desired", RigidTransform(R_DOWN, p))
    run.fix("baxter.left.gripper_width", [0.0])
    run.advance(0.5)
    X_C0 = run.out("cube.red.X_WC")
    for k in range(1, 11):  # lift 6 cm in 0.5 s
        run.fix("baxter.left.X_WE_desired", RigidTransform(R_DOWN, p + [0, 0, 0.006 * k]))
        run.advance(0.5 + 0.05 * k)
    run.advance(1.5)
    X_C1, X_E1 = run.out("cube.red.X_WC"), run.out("baxter.left.X_WE")
    assert X_C1.translation()[2] - X_C0.translation()[2] > 0.05       # lifted >= 5 cm
    offset = X_E1.inverse() @ X_C1
    assert np.linalg.norm(offset.translation()[:2]) < 3e-3            # still centred between the pads
    assert _angle_deg(X_C0, X_C1) < 5.0


def test_endpoint_pushes_a_cube_along_the_table():
    """Closed fingers behind the cube (at -x), pushed 12 cm forward along +x."""
    from drake_dmp.station import build_station_with_handle, load_scenario

    s = load_scenario("one_cube")
    cube = s.cubes[0]
    start = np.array([cube.xy[0] - 0.5 * cube.size[0] - 0.025, cube.xy[1], s.table.height + 0.02])
    _, probe = build_station_with_handle(s)
    q = solve_arm_ik(probe, "left", RigidTransform(R_DOWN, start))
    s.baxter.initial_gripper_width = 0.0
    run = make_run(s, arm_q={"left": q})
    X_C0 = run.out("cube.red.X_WC")
    n = 30
    for k in range(1, n + 1):  # 15 cm in 1.5 s
        run.fix("baxter.left.X_WE_desired", RigidTransform(R_DOWN, start + [0.15 * k / n, 0, 0]))
        run.advance(0.05 * k)
    run.advance(2.0)
    X_C1 = run.out("cube.red.X_WC")
    moved = X_C1.translation() - X_C0.translation()
    assert moved[0] > 0.08                                            # pushed >= 8 cm
    assert abs(moved[2]) < 2e-3                                       # still on the table
    assert np.degrees(np.arccos(np.clip(X_C1.rotation().matrix()[2, 2], -1, 1))) < 5.0   # upright
