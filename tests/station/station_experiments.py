"""Measurement experiments on the station: settling drift, tracking error, grasp and push results.

Each function builds a fresh station from a scenario, runs one short simulation and returns plain
numbers; the station tests assert thresholds on them and ``tests/benchmarks/bench_station.py``
prints them per contact option.
"""

from __future__ import annotations

import dataclasses as dc
import time

import numpy as np
from pydrake.math import RigidTransform

from drake_dmp.dmp.rotations import rotation_angle
from drake_dmp.station import contacts
from drake_dmp.station.facts import JAW_GAP_CLOSED
from drake_dmp.station.geometry import tilt_deg
from drake_dmp.station.harness import R_WE_DOWN, StationHarness
from drake_dmp.station.ik import solve_arm_ik
from drake_dmp.station.scenario import Scenario
from drake_dmp.station.scenario import as_scenario as _scenario


def angle_deg(Xa: RigidTransform, Xb: RigidTransform) -> float:
    """Angle of the relative rotation between two poses [deg]."""
    return float(np.degrees(rotation_angle(Xa.rotation().matrix(), Xb.rotation().matrix())))


@dc.dataclass
class Settling:
    drift_mm: float       # largest cube displacement between t=0.5 s and the end
    rotation_deg: float   # largest cube rotation over the same interval
    height_error_mm: float  # largest |z - resting height| at the end
    wall_s: float


def settling(scenario: Scenario | str = "default", duration: float = 10.0) -> Settling:
    """Cubes left alone on the table (Baxter holding still) for ``duration`` seconds after 0.5 s."""
    s = _scenario(scenario)
    run = StationHarness.make(s)
    run.advance(0.5)
    start = {c.name: run.out(f"cube.{c.name}.X_WC") for c in s.cubes}
    t0 = time.perf_counter()
    run.advance(0.5 + duration)
    wall = time.perf_counter() - t0
    drift = rot = height = 0.0
    for c in s.cubes:
        X = run.out(f"cube.{c.name}.X_WC")
        drift = max(drift, 1e3 * float(np.linalg.norm(X.translation() - start[c.name].translation())))
        rot = max(rot, angle_deg(start[c.name], X))
        height = max(height, 1e3 * abs(float(X.translation()[2]) - s.cube_center_z(c)))
    return Settling(drift, rot, height, wall)


def circle_target(X0: RigidTransform, t: float, radius: float = 0.05, period: float = 4.0) -> RigidTransform:
    """A circle in the horizontal plane through X0, towards the robot's centre line (-y for the left arm)."""
    w = 2 * np.pi / period
    return RigidTransform(X0.rotation(), X0.translation() + [radius * np.sin(w * t), -radius * (1 - np.cos(w * t)), 0])


@dc.dataclass
class Tracking:
    max_error_mm: float    # measured endpoint vs target, after the transient
    mean_error_mm: float
    flagged: bool          # ik_status ever reported unreachable
    right_arm_drift_mm: float  # the other (held) arm
    head_drift_rad: float      # the head pan (held)
    wall_s: float
    blocked: bool = False      # ik_status ever reported the arm blocked


def tracking(scenario: Scenario | str = "default", duration: float = 4.0, settle: float = 1.5,
             step: float = 0.02) -> Tracking:
    """The left endpoint follows :func:`circle_target` (5 cm radius, 7.9 cm/s)."""
    run = StationHarness.make(scenario)
    X0 = run.station.initial_endpoint_pose("left")
    errors, flagged, blocked, t = [], False, False, 0.0
    t0 = time.perf_counter()
    while t < duration - 1e-9:
        run.fix("baxter.left.X_WE_desired", circle_target(X0, t))
        t += step
        run.advance(t)
        if t > settle:
            X = run.out("baxter.left.X_WE")
            errors.append(float(np.linalg.norm(X.translation() - circle_target(X0, t - step).translation())))
            status = run.out("baxter.left.ik_status")
            flagged |= bool(status[0])
            blocked |= bool(status[5])
    wall = time.perf_counter() - t0
    X_r = run.out("baxter.right.X_WE")
    drift_r = float(np.linalg.norm(X_r.translation() - run.station.initial_endpoint_pose("right").translation()))
    head = run.station.controller_baxter.joint("head_pan").position_start()
    head_drift = abs(float(run.out("baxter.state")[head] - run.station.q0[head]))
    return Tracking(1e3 * max(errors), 1e3 * float(np.mean(errors)), flagged, 1e3 * drift_r, head_drift, wall,
                    blocked)


def _start_at(scenario: Scenario, p_WE: np.ndarray, gripper_width: float | None) -> StationHarness:
    probe = StationHarness.make(scenario)
    q = solve_arm_ik(probe.station, "left", RigidTransform(R_WE_DOWN, p_WE))
    widths = None if gripper_width is None else {"left": gripper_width}
    return StationHarness.make(scenario, arm_q={"left": q}, gripper_widths=widths)


@dc.dataclass
class Grasp:
    lift_mm: float         # how far the cube rose
    slip_mm: float         # change of the cube's position in the endpoint frame during the lift
    rotation_deg: float    # cube rotation during the lift
    wall_s: float


def grasp(scenario: Scenario | str = "one_cube", lift: float = 0.06) -> Grasp:
    """Open gripper around the first cube (pads 1.8 cm above the table), close, lift ``lift`` in 0.5 s."""
    s = _scenario(scenario)
    cube = s.cubes[0]
    p = np.array([cube.xy[0], cube.xy[1], s.table.height + 0.018])
    run = _start_at(s, p, None)
    t0 = time.perf_counter()
    run.fix("baxter.left.X_WE_desired", RigidTransform(R_WE_DOWN, p))
    run.fix("baxter.left.gripper_width", [run.station.gripper_closed("left")])
    run.advance(0.5)
    X_C0, X_E0 = run.out(f"cube.{cube.name}.X_WC"), run.out("baxter.left.X_WE")
    for k in range(1, 11):
        run.fix("baxter.left.X_WE_desired", RigidTransform(R_WE_DOWN, p + [0, 0, lift * k / 10]))
        run.advance(0.5 + 0.05 * k)
    run.advance(1.5)
    X_C1, X_E1 = run.out(f"cube.{cube.name}.X_WC"), run.out("baxter.left.X_WE")
    slip = np.linalg.norm((X_E1.inverse() @ X_C1).translation() - (X_E0.inverse() @ X_C0).translation())
    return Grasp(1e3 * float(X_C1.translation()[2] - X_C0.translation()[2]), 1e3 * float(slip),
                 angle_deg(X_C0, X_C1), time.perf_counter() - t0)


@dc.dataclass
class Push:
    pushed_mm: float       # cube displacement along the push (+x)
    sideways_mm: float
    lift_mm: float         # |dz| of the cube (0 = stayed on the table)
    tilt_deg: float
    wall_s: float


def push(scenario: Scenario | str = "one_cube", distance: float = 0.15, duration: float = 1.5) -> Push:
    """Closed fingers 2.5 cm behind the first cube push it ``distance`` forward (+x) in ``duration``."""
    s = _scenario(scenario)
    cube = s.cubes[0]
    start = np.array([cube.xy[0] - 0.5 * cube.size[0] - 0.025, cube.xy[1], s.table.height + 0.02])
    run = _start_at(s, start, JAW_GAP_CLOSED["left"])
    X_C0 = run.out(f"cube.{cube.name}.X_WC")
    t0, n = time.perf_counter(), 30
    for k in range(1, n + 1):
        run.fix("baxter.left.X_WE_desired", RigidTransform(R_WE_DOWN, start + [distance * k / n, 0, 0]))
        run.advance(duration * k / n)
    run.advance(duration + 0.5)
    X_C1 = run.out(f"cube.{cube.name}.X_WC")
    d = X_C1.translation() - X_C0.translation()
    return Push(1e3 * float(d[0]), 1e3 * abs(float(d[1])), 1e3 * abs(float(d[2])), tilt_deg(X_C1),
                time.perf_counter() - t0)


def contact_forces(run: StationHarness) -> dict[tuple[str, str], float]:
    """|force| [N] of every touching pair now, by labels (cubes as ``cube_<name>``, the table as
    ``world``); see :func:`drake_dmp.station.contacts.contact_forces` for a caller's own diagram."""
    results = run.diagram.GetOutputPort("contact_results").Eval(run.context)
    return contacts.contact_forces(run.station.plant, results, run.station.scene_graph.model_inspector())


def grip_forces(scenario: Scenario | str = "one_cube", hold: float = 1.0) -> tuple[float, float]:
    """Squeezing force [N] of the left hand's two pads on the first cube, closed for ``hold`` s."""
    s = _scenario(scenario)
    cube = s.cubes[0]
    p = np.array([cube.xy[0], cube.xy[1], s.table.height + 0.018])
    run = _start_at(s, p, None)
    run.fix("baxter.left.X_WE_desired", RigidTransform(R_WE_DOWN, p))
    run.fix("baxter.left.gripper_width", [run.station.gripper_closed("left")])
    run.advance(hold)
    forces = contact_forces(run)
    cube_label = f"cube_{cube.name}"
    return tuple(forces.get(tuple(sorted((f"l_gripper_{f}_finger_tip", cube_label))), 0.0) for f in ("l", "r"))
