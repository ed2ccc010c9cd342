"""Section ``starts``: which perturbed starts of the ``start`` and ``start30`` sets can be executed.

For each task on the default scene, the start-pose offsets of a grid over the sets' bounds (thesis
3.2.3: +-50 % of the cube size on each axis, +-5 deg on each Euler angle, +-30 deg on the angles
that barely change in the demonstration): the 64 corners of the box plus seeded uniform samples
inside it.  Each offset is checked with the start-pose IK
that ``execute`` uses (:func:`drake_dmp.tasks.execution.start_configuration`: the pose reached
from the initial configuration by a continuous motion); the result is the feasible fraction per
task and set.  A start it misses is also solved from the IK's further guesses
(:func:`drake_dmp.station.ik.arm_ik_guesses`): ``other_branch`` counts the starts only such a
configuration reaches (the arm folded at its limits, from where the tasks' motions cannot be
followed: the feasibility such a check reported before).  No simulation: the Euler ranges that decide 5 or 30 deg are
the scripted operator's commanded signal's (the recorded demonstration follows it within the
tremor, well below the 15 deg threshold's margin).

With ``--execute N``, N of each task's feasible starts (spread evenly over the grid, corners
first) are also simulated (full contact, as ``validate`` runs a case of the set) and the executed
successes counted: a feasible start the arm then cannot follow from is a failure of the check.

Run alone: ``python tests/benchmarks/bench_starts.py [--samples N] [--tasks ...] [--execute N]``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time

import numpy as np

TASKS = ("reach", "push-one", "push-two", "pick-place")
SETS = ("start", "start30")


def bounds(task: str, set_name: str, scenario) -> np.ndarray:
    """``(6,)`` half-widths of the set's start offsets (dx, dy, dz [m], droll, dpitch, dyaw [rad])."""
    from drake_dmp.tasks.perturbations import BARELY_CHANGES_DEG
    from drake_dmp.tasks.scene import scene_geometry, task_scene

    scene = task_scene(task, scenario)
    geometry = scene_geometry(scene)
    euler = operator_euler_range_deg(task, scene)
    wide = set_name == "start30"
    limit = np.where(euler < BARELY_CHANGES_DEG, 30.0 if wide else 5.0, 5.0)
    return np.concatenate([0.5 * np.asarray(geometry.cube_size), np.radians(limit)])


def operator_euler_range_deg(task: str, scene) -> np.ndarray:
    """(roll, pitch, yaw) range [deg] of the scripted operator's commanded orientation for ``task``."""
    from drake_dmp.dmp.rotations import matrix_to_euler_zyx
    from drake_dmp.tasks.demonstrator import task_arm, task_tool
    from drake_dmp.tasks.operator import drive
    from drake_dmp.tasks.rig import build_rig
    from drake_dmp.tasks.scene import scene_geometry
    from drake_dmp.tasks.specs import task_waypoints

    probe = build_rig(scene, task_arm(scene))
    X0 = probe.endpoint_pose()
    waypoints = task_waypoints(task, scene_geometry(scene), task_tool(probe.side, X0))
    signal = drive(X0.translation(), X0.rotation().matrix(), waypoints, seed=0)
    euler = np.array([matrix_to_euler_zyx(R) for R in signal.R])
    return np.degrees(np.ptp(np.unwrap(euler, axis=0), axis=0))[::-1]


def offsets(half: np.ndarray, samples: int, seed: int = 0) -> np.ndarray:
    """The 64 corners of the box ``[-half, half]`` and ``samples`` seeded uniform points inside it."""
    corners = np.array(list(itertools.product((-1.0, 1.0), repeat=6))) * half
    rng = np.random.default_rng(seed)
    return np.vstack([corners, rng.uniform(-1.0, 1.0, (samples, 6)) * half])


def feasibility(task: str, set_name: str, scenario, samples: int = 64, seed: int = 0) -> dict:
    """Feasible fraction of the grid's starts for ``task`` and ``set_name``, with the failing offsets."""
    from drake_dmp.errors import UnreachableGoalError
    from drake_dmp.station.ik import arm_ik_guesses
    from drake_dmp.tasks.demonstrator import task_arm
    from drake_dmp.tasks.execution import offset_pose, start_configuration
    from drake_dmp.tasks.rig import build_rig
    from drake_dmp.tasks.scene import task_scene

    scene = task_scene(task, scenario)
    probe = build_rig(scene, task_arm(scene))
    half = bounds(task, set_name, scenario)
    grid = offsets(half, samples, seed)
    ok = np.zeros(len(grid), dtype=bool)
    t0 = time.perf_counter()
    for i, off in enumerate(grid):
        try:
            start_configuration(probe, off)
            ok[i] = True
        except UnreachableGoalError:
            pass
    seconds = (time.perf_counter() - t0) / len(grid)
    guesses = arm_ik_guesses(probe.station, probe.side)
    other = 0
    for off in grid[~ok]:
        try:
            probe.solve_ik(offset_pose(probe.endpoint_pose(), off), guesses=guesses)
            other += 1
        except UnreachableGoalError:
            pass
    n_c = 64
    return {"task": task, "set": set_name, "n": len(grid), "feasible": int(ok.sum()), "other_branch": other,
            "fraction": float(ok.mean()), "corners_feasible": int(ok[:n_c].sum()), "corners": n_c,
            "half_widths": [round(float(v), 4) for v in half],
            "seconds_per_start": seconds, "feasible_mask": ok.tolist(),
            "failing": [[round(float(v), 4) for v in off] for off in grid[~ok]]}


def task_inputs_of(task: str, scenario):
    """The task's recorded demonstration and learned model, as ``validate`` gives them to a case."""
    from drake_dmp.tasks.demonstrator import record
    from drake_dmp.tasks.execution import learn
    from drake_dmp.tasks.validate import task_inputs

    rec = record(task, scenario, 0)
    return task_inputs(task, learn(rec.demo, task), rec.demo, rec.segments, scenario)


def executed(row: dict, inputs, count: int, workers: int = 2, seed: int = 0) -> dict:
    """Simulate ``count`` of ``row``'s feasible starts (every k-th of the grid) as ``validate`` runs
    a case of the set with ``inputs`` (:func:`task_inputs_of`); the row gains ``executed``
    (successes / runs) and the failed offsets."""
    from drake_dmp.tasks.perturbations import Perturbation
    from drake_dmp.tasks.validate import Case, run_cases

    grid = offsets(np.asarray(row["half_widths"]), row["n"] - row["corners"], seed)
    feasible = grid[np.asarray(row["feasible_mask"], dtype=bool)]
    chosen = feasible[:: max(1, len(feasible) // count)][:count]
    cases = [Case(row["task"], row["set"], i, inputs, Perturbation(row["set"], i, start_offset=tuple(map(float, off))))
             for i, off in enumerate(chosen)]
    results = run_cases(cases, workers=workers)
    ok = [bool(r["success"]) for r in results]
    return {**row, "executed": int(sum(ok)), "runs": len(ok),
            "execute_failures": [[round(float(v), 4) for v in chosen[i]] + [results[i]["reason"]]
                                 for i in range(len(ok)) if not ok[i]]}


def starts(tasks=TASKS, sets=SETS, samples: int = 64, seed: int = 0, execute: int = 0, workers: int = 2) -> dict:
    """The section's result: one row per task and set, and a Markdown table of them."""
    from drake_dmp.station.scenario import load_scenario

    scenario = load_scenario("default")
    rows = [feasibility(t, s, scenario, samples, seed) for t in tasks for s in sets]
    if execute:
        inputs = {t: task_inputs_of(t, scenario) for t in tasks}  # one demonstration per task, for both sets
        rows = [executed(r, inputs[r["task"]], execute, workers, seed) for r in rows]
    met = all(r["feasible"] == r["n"] and r.get("executed", 0) == r.get("runs", 0) for r in rows)
    return {"rows": rows, "table": table(rows), "met": met}


def table(rows) -> str:
    runs = any("runs" in r for r in rows)
    head = ("| task | set | feasible | fraction | corners | only another branch reaches | ms / start |"
            + (" executed |" if runs else "") + "\n|---|---|---|---|---|---|---|" + ("---|" if runs else "") + "\n")
    return head + "\n".join(
        f"| {r['task']} | {r['set']} | {r['feasible']}/{r['n']} | {100 * r['fraction']:.0f} % "
        f"| {r['corners_feasible']}/{r['corners']} | {r['other_branch']} "
        f"| {1000 * r['seconds_per_start']:.0f} |" + (f" {r['executed']}/{r['runs']} |" if runs else "")
        for r in rows) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--tasks", nargs="+", default=list(TASKS), choices=TASKS)
    p.add_argument("--sets", nargs="+", default=list(SETS), choices=SETS)
    p.add_argument("--samples", type=int, default=64, help="random starts per task and set, beside the 64 corners")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--execute", type=int, default=0, metavar="N",
                   help="also simulate N feasible starts per task and set (default: none)")
    p.add_argument("--workers", type=int, default=2, help="processes for --execute")
    p.add_argument("--json", default=None, metavar="FILE")
    args = p.parse_args(argv)
    result = starts(args.tasks, args.sets, args.samples, args.seed, args.execute, args.workers)
    print(result["table"])
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
