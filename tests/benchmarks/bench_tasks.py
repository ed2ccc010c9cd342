"""Sections ``station``, ``tasks`` and ``sweep``: the speed of the simulated station.

* ``station``: ``bench_station.py`` (real-time factor of the default scene for each contact
  option), run from here so one command measures everything;
* ``tasks``: for each task (reach, push-one, push-two, pick-place) record the scripted
  demonstration (``tasks.demonstrator.record``), learn it (``tasks.execution.learn``) and execute the
  learned DMP with contact (``tasks.execution.execute``).  The real-time factor is simulated seconds
  per wall second of the contact simulation itself (``Simulator.AdvanceTo`` loop, as the task
  layer times it), for the demonstration run and for the DMP run;
  Each task also gets a ``station-limit`` real-time factor: the plant alone (same scenario and
  contact settings, no Python system) with the DMP run's logged arm angles replayed as the joint
  command through C++ systems (``TrajectorySource`` -> ``StateInterpolatorWithDiscreteDerivative`` ->
  the station's desired-state selector), the task hand's commanded jaw gap (the run's gripper
  schedule) with it; the other arm and hand hold their initial values;
  ``rtf / limit_rtf`` is the task's fraction of the physical limit; the section also times the
  start-up of ``drake-dmp simulate reach`` (a fresh interpreter, from launch to the first
  ``Simulator.AdvanceTo``, the scripted demonstration's; best of :data:`STARTUP_REPEATS`);
* ``sweep``: the same small validation sweep (``tasks.validate.run_cases``, nominal cases of
  reach and push-one, 2 seeds each; quick: reach only; cases prepared as ``drake-dmp validate``
  prepares them) on 1 and on 2 workers.  One worker runs
  the cases in this process (what ``drake-dmp validate --workers 1`` does), two workers run
  them in a process pool whose start-up (importing pydrake in each worker) is part of the time;
  the demonstrations are recorded and learned once, before both sweeps, and not timed.
"""

from __future__ import annotations

import importlib.util
import io
import logging
import os
import subprocess
import sys
import tempfile
import time
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np

log = logging.getLogger("drake_dmp.bench")

TASKS = ("reach", "push-one", "push-two", "pick-place")
HERE = Path(__file__).resolve().parent
STARTUP_REPEATS = 3
#: Run in a fresh interpreter: ``drake-dmp simulate reach`` until its first simulated step, which
#: prints the wall clock and ends the process.
STARTUP_PROBE = """
import os, sys, time
import pydrake.systems.analysis as analysis
def first_step(self, t):
    print(repr(time.time()), flush=True)
    os._exit(0)
analysis.Simulator.AdvanceTo = first_step
from drake_dmp.cli import main
sys.exit(main(["simulate", "reach"]))
"""


def station_contact(quick: bool) -> dict:
    """The contact-option benchmark; its printed table is kept as it is."""
    path = HERE / "bench_station.py"
    if not path.exists():
        raise FileNotFoundError(f"{path.name} is not in {HERE} yet")
    spec = importlib.util.spec_from_file_location("bench_station", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    if not hasattr(mod, "main"):
        raise AttributeError(f"{path.name} has no main(argv)")
    buf = io.StringIO()
    with redirect_stdout(buf):
        try:
            result = mod.main(["--repeats", "1"] if quick else [])
        except SystemExit as exc:  # its argparse refused the arguments
            raise RuntimeError(f"{path.name} exited with {exc.code}: {buf.getvalue()[-200:]}") from None
    text = buf.getvalue().strip()
    out = {"table": "Station, contact options (tests/benchmarks/bench_station.py):\n" + text}
    if isinstance(result, dict):
        out["result"] = result
    return out


def _one_task(task: str, scenario, seed: int = 0) -> dict:
    from drake_dmp.tasks.demonstrator import record
    from drake_dmp.tasks.execution import execute, learn

    rec = record(task, scenario, seed)
    demo_sim, demo_wall = float(rec.log.t[-1]), float(rec.log.wall_seconds)
    model = learn(rec.demo, task)
    cpu0, wall0 = time.process_time(), time.perf_counter()
    out = execute(task, scenario, model, rec.demo, segments=getattr(rec, "segments", None))
    cpu, wall_all = time.process_time() - cpu0, time.perf_counter() - wall0
    rtf = out.sim_seconds / out.wall_seconds if out.wall_seconds else None
    row = {"task": task, "success": bool(out.success), "reason": out.reason,
           "sim_seconds": out.sim_seconds, "wall_seconds": out.wall_seconds, "rtf": rtf,
           "execute_cpu_seconds": cpu, "execute_wall_seconds": wall_all,
           "rtf_cpu": out.sim_seconds / cpu if cpu else None,
           "demo_sim_seconds": demo_sim, "demo_wall_seconds": demo_wall,
           "demo_rtf": demo_sim / demo_wall if demo_wall else None}
    try:
        row["limit_rtf"] = station_limit(scenario, out.log, out.diagram.GetSubsystemByName("gripper_schedule"))
        row["of_limit"] = rtf / row["limit_rtf"] if rtf else None
    except Exception as exc:  # noqa: BLE001 - the limit is extra information
        log.warning("station-limit of %s not measured: %s", task, exc)
        row["limit_rtf"] = row["of_limit"] = None
    row["note"] = (f"DMP run {out.sim_seconds:.1f} s simulated in {out.wall_seconds:.1f} s wall; per CPU second "
                   f"{row['rtf_cpu']:.2f}x; task {'succeeded' if out.success else 'FAILED'}")
    log.info("task %s", row)
    return row


def station_limit(scenario, task_log, gripper=None, extra=()) -> float:
    """Real-time factor of the plant alone replaying ``task_log``'s arm angles and the jaw gaps
    commanded by ``gripper`` (the run's ``GripperSchedule``; None: the initial gap) to that arm's
    hand (see the module doc).  The pushes are made with the closed hand: replaying the initial
    open one would touch the cube with other geometry (and ran push-one's plant ~15 % faster).
    ``extra`` systems join the replay's Diagram (``plant_interference.py`` adds Python work)."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import (
        MatrixGain,
        StateInterpolatorWithDiscreteDerivative,
        TrajectorySource,
    )
    from pydrake.trajectories import PiecewisePolynomial

    from drake_dmp.station import controllers as ctl
    from drake_dmp.station.builder import add_station_plant, make_simulator
    from drake_dmp.station.facts import SIDES

    builder = DiagramBuilder()
    plant, _, baxter, _ = add_station_plant(builder, scenario)
    ctrl_plant, ctrl_baxter = ctl.make_controller_plant(scenario)
    arms = ctl.initial_arm_positions(scenario, ctrl_baxter)
    widths = {s: ctl.initial_gripper_width(scenario, ctrl_baxter, s) for s in SIDES}
    side = min(arms, key=lambda s: float(np.abs(arms[s] - task_log.q[0]).max()))  # the logged arm
    if gripper is None:
        gaps = np.full(len(task_log.t), widths[side])
    else:
        gripper_context = gripper.CreateDefaultContext()
        gaps = []
        for t in task_log.t:
            gripper_context.SetTime(float(t))
            gaps.append(float(gripper.get_output_port().Eval(gripper_context)[0]))
    q = np.stack([ctl.full_positions(ctrl_baxter, {**arms, side: qk}, {**widths, side: w})
                  for qk, w in zip(task_log.q, gaps)])
    plant.SetDefaultPositions(baxter.model_instance, q[0])
    source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold(task_log.t, q.T)))
    interp = builder.AddSystem(StateInterpolatorWithDiscreteDerivative(q.shape[1], scenario.control.diff_ik_period,
                                                                        True))
    selector = builder.AddSystem(MatrixGain(ctl.desired_state_selector(plant, baxter, ctrl_plant)))
    builder.Connect(source.get_output_port(), interp.get_input_port())
    builder.Connect(interp.get_output_port(), selector.get_input_port())
    builder.Connect(selector.get_output_port(), plant.get_desired_state_input_port(baxter.model_instance))
    for system in extra:
        builder.AddSystem(system)
    diagram = builder.Build()
    simulator = make_simulator(diagram, scenario)
    interp.set_initial_position(interp.GetMyMutableContextFromRoot(simulator.get_mutable_context()), q[0])
    simulator.Initialize()
    wall = time.perf_counter()
    simulator.AdvanceTo(float(task_log.t[-1]))
    return float(task_log.t[-1] - task_log.t[0]) / (time.perf_counter() - wall)


def startup(repeats: int = STARTUP_REPEATS) -> float | None:
    """Seconds from launching ``drake-dmp simulate reach`` to its first simulated step (best of ``repeats``)."""
    best = None
    for _ in range(repeats):
        t0 = time.time()
        run = subprocess.run([sys.executable, "-c", STARTUP_PROBE], capture_output=True, text=True, timeout=300,
                             check=False)
        lines = run.stdout.strip().splitlines()
        try:
            seconds = float(lines[-1]) - t0
        except (IndexError, ValueError):
            log.warning("start-up not measured: %s", run.stderr[-300:])
            return None
        best = seconds if best is None else min(best, seconds)
    return best


def tasks(quick: bool) -> dict:
    from drake_dmp.station.scenario import load_scenario

    scenario = load_scenario("default")
    rows = []
    for task in (TASKS[:2] if quick else TASKS):
        try:
            rows.append(_one_task(task, scenario))
        except Exception as exc:  # noqa: BLE001 - one task failing must not hide the others
            log.warning("task %s not measured: %s", task, exc)
            rows.append({"task": task, "rtf": None, "note": f"not measured: {type(exc).__name__}: {exc}"})
    lines = ["Station, task simulations (real-time factor = simulated s / wall s of the contact simulation;",
             "  'per CPU s' = simulated s / CPU s of the whole execute call, Diagram build included):",
             "  'station-limit' = the plant alone replaying the run's arm angles and jaw gaps (no Python system), same run;",
             (f"  {'task':11} {'DMP run RTF':>11} {'per CPU s':>9} {'demo RTF':>9} {'sim s':>6} {'wall s':>7} "
              f"{'station-limit':>13} {'of limit':>8}  outcome")]
    for r in rows:
        if r.get("rtf") is None:
            lines.append(f"  {r['task']:11} {r['note']}")
            continue
        limit = "-" if r.get("limit_rtf") is None else f"{r['limit_rtf']:.2f}"
        frac = "-" if r.get("of_limit") is None else f"{r['of_limit']:.2f}"
        lines.append(f"  {r['task']:11} {r['rtf']:11.2f} {r['rtf_cpu']:9.2f} {r['demo_rtf']:9.2f} {r['sim_seconds']:6.1f} "
                     f"{r['wall_seconds']:7.1f} {limit:>13} {frac:>8}  {'success' if r['success'] else 'failure: ' + r['reason']}")
    start = startup(1 if quick else STARTUP_REPEATS)
    lines.append("  start-up of 'drake-dmp simulate reach', launch to the first simulated step: "
                 + ("not measured" if start is None else f"{start:.2f} s"))
    return {"tasks": rows, "startup_seconds": start, "table": "\n".join(lines)}


def _prepare_cases(task_names, seeds: int, folder: Path):
    """The sweep's cases as ``drake-dmp validate`` prepares them (``folder`` is unused: cases carry
    their inputs)."""
    from drake_dmp.station.scenario import load_scenario
    from drake_dmp.tasks.demonstrator import record
    from drake_dmp.tasks.execution import learn
    from drake_dmp.tasks.validate import make_cases, plan, task_inputs

    scenario = load_scenario("default")
    inputs = {}
    for task in task_names:
        rec = record(task, scenario, 0)
        inputs[task] = task_inputs(task, learn(rec.demo, task), rec.demo, rec.segments, scenario)
    return make_cases(plan(task_names, ["nominal"], seeds), inputs, scenario)


def sweep(quick: bool) -> dict:
    from drake_dmp.tasks.validate import run_cases

    task_names = ("reach",) if quick else ("reach", "push-one")
    with tempfile.TemporaryDirectory(prefix="drake_dmp_bench_") as tmp:
        cases = _prepare_cases(task_names, 2, Path(tmp))
        walls, cpus, outcomes = {}, {}, {}
        for workers in (1, 2):
            t0, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu()
            rows = run_cases(cases, workers=workers, progress=False)
            walls[workers] = time.perf_counter() - t0
            # CPU seconds of the cases: this process for 1 worker, the pool's (joined) workers for 2
            cpus[workers] = (time.process_time() - c0) if workers == 1 else (_children_cpu() - k0)
            outcomes[workers] = [bool(r.get("success")) for r in rows]
            log.info("sweep %d worker(s): %.1f s, success %s", workers, walls[workers], outcomes[workers])
    speedup = walls[1] / walls[2] if walls[2] else None
    cores = cpus[2] / walls[2] if walls[2] else None
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    note = (f"{len(cases)} cases ({', '.join(task_names)} x nominal x 2 seeds): 1 worker {walls[1]:.1f} s wall "
            f"({cpus[1]:.1f} CPU s), 2 workers {walls[2]:.1f} s wall ({cpus[2]:.1f} CPU s, i.e. {cores:.2f} cores "
            f"busy on average); same outcomes: {outcomes[1] == outcomes[2]}; load average {load:.1f}")
    table = "Validation sweep, 1 vs 2 workers:\n  " + note + f"\n  speedup {speedup:.2f}"
    return {"cases": len(cases), "wall_1": walls[1], "wall_2": walls[2], "cpu_1": cpus[1], "cpu_2": cpus[2],
            "cores_used_2": cores, "speedup": speedup, "same_outcomes": outcomes[1] == outcomes[2],
            "load_avg": load, "note": note, "table": table}


def _children_cpu() -> float:
    """User + system CPU seconds of this process's terminated, waited-for children."""
    import resource

    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime
