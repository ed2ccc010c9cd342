"""The validation sweep: task x perturbation set x seed, run in parallel.

Each case is independent and deterministic (its seed fixes the perturbation, and the
demonstration of each task is recorded once, with the sweep's ``demo_seed``, before the sweep), so
the same seed gives the same result whichever worker runs it.  A :class:`Case` carries everything
its run needs (model JSON, demonstration, segments, scenario YAML, the drawn perturbation), so a
worker needs no shared file system.  Cases run in local processes
(:class:`concurrent.futures.ProcessPoolExecutor`) by default, or on a Dask cluster when a scheduler
address is given; a tqdm bar shows progress.  Each finished case is handed to ``on_row`` at once
(:mod:`.sweep_store` appends it to the sweep's CSV); a case whose worker died is retried and
otherwise reported as an error row.  The summary is a Markdown table (one row per task and set:
success rate, final cube errors, run time).
"""

from __future__ import annotations

import csv
import json
import logging
import math
import os
from collections import deque
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed

from ..errors import ParameterError, field_error
from .demonstrator import task_arm
from .execution import run_case
from .perturbations import FIXED_CASES, SETS, TASK_SETS, Perturbation, draw, travel_path
from .scene import scene_geometry, task_scene

log = logging.getLogger(__name__)

#: ``cube_errors`` is a JSON object, each moved cube's distance [m] from its own slot;
#: ``cube_error_max`` / ``cube_error_mean`` are over those distances.
COLUMNS = ("task", "set", "seed", "success", "feasible", "reason", "cube_error_max", "cube_error_mean", "cube_errors",
           "reach_position_error", "reach_pointing_error_deg",
           "sim_seconds", "wall_seconds", "realtime_factor", "warnings", "error", "min_clearance",
           "obstacle_contacts")
#: Runs of a case whose worker process died, beyond the first, before it becomes an error row.
RETRIES = 2


@dataclass(frozen=True, eq=False)
class TaskInputs:
    """What every case of one task needs, carried by value (shared by the task's cases in memory).

    ``model_json``: the learned model as JSON text; ``demo``: the demonstration it was learned
    on; ``segments``: that demonstration's segments (or None); ``scenario_yaml``: the scene the
    demonstration was recorded in, as YAML text.
    """

    task: str
    model_json: str
    demo: object
    segments: tuple | None
    scenario_yaml: str


def task_inputs(task: str, model, demo, segments, scenario) -> TaskInputs:
    """The :class:`TaskInputs` of ``task`` from a loaded model, demonstration, segments and scenario."""
    return TaskInputs(task, json.dumps(model.to_dict()), demo, tuple(segments) if segments else None,
                      yaml_dump_typed(scenario))


@dataclass(frozen=True, eq=False)
class Case:
    """One run of a sweep: ``(task, set, seed)``, its drawn perturbation and its task's inputs."""

    task: str
    set: str
    seed: int
    inputs: TaskInputs
    perturbation: Perturbation
    coupling: bool = False  # phase stopping (Ijspeert et al. 2013), ``--phase-stop``
    avoid: bool = True      # obstacle coupling; ``--no-avoid`` turns it off
    whole_dmp: bool = False  # push tasks from a perturbed start as the thesis's whole DMP, ``--whole-dmp``

    @property
    def key(self) -> tuple[str, str, int]:
        return (self.task, self.set, self.seed)


def plan(tasks: Iterable[str], sets: Iterable[str] | None, seeds: int) -> list[tuple[str, str, int]]:
    """The (task, set, seed) triples of a sweep; a set that does not apply to a task is skipped.

    A random set runs seeds ``0 .. seeds-1``; a deterministic set (:data:`FIXED_CASES`, e.g. the
    four ``corners`` of reach) runs each of its cases once whatever ``seeds`` is, since another
    seed would repeat the same simulation.  An empty sweep (no requested set applies to any
    requested task) is a :class:`ParameterError` naming the combination.
    """
    if seeds < 1:
        raise field_error(ParameterError, "seeds", seeds, "must be >= 1")
    tasks = list(tasks)
    if sets is not None:
        sets = list(sets)
        for s in sets:
            if s not in SETS:
                raise field_error(ParameterError, "sets", s, f"unknown perturbation set; have {SETS}")
    out = []
    for task in tasks:
        chosen = [s for s in TASK_SETS[task] if sets is None or s in sets]
        if not chosen:
            log.warning("validate: no requested set applies to %s (it takes %s)", task, ", ".join(TASK_SETS[task]))
        for s in chosen:
            out += [(task, s, seed) for seed in range(FIXED_CASES.get(s, seeds))]
    if not out:
        takes = "; ".join(f"{t} takes {', '.join(TASK_SETS[t])}" for t in tasks)
        raise ParameterError(f"--tasks={' '.join(tasks)} --sets={' '.join(sets or ())}: "
                             f"empty sweep, no set applies to these tasks ({takes})")
    return out


def make_cases(triples: Iterable[tuple[str, str, int]], inputs: dict[str, TaskInputs], scenario,
               coupling: bool = False, avoid: bool = True, whole_dmp: bool = False) -> list[Case]:
    """The cases of ``triples``, each drawing its perturbation on the task's scene of ``scenario``.

    ``inputs`` maps each task to its :class:`TaskInputs`; the start perturbation's Euler ranges
    are the demonstration's (thesis 3.2.3), its sign the task arm's side; the obstacle set's box
    is placed on the demonstration's free travel (:func:`~.perturbations.travel_path`).
    """
    cases, drawn = [], {}
    for task, s, seed in triples:
        if task not in drawn:
            scene = task_scene(task, scenario)
            demo = inputs[task].demo
            euler = np.degrees(np.ptp(np.unwrap(demo.euler_zyx, axis=0), axis=0))[::-1]  # roll, pitch, yaw
            drawn[task] = (scene_geometry(scene), euler, 1.0 if task_arm(scene) == "left" else -1.0,
                           travel_path(demo, inputs[task].segments))
        geometry, euler, side, path = drawn[task]
        try:
            pert = draw(s, task, seed, geometry, euler_range_deg=euler, side=side, path=path)
        except ParameterError as exc:  # this scene has no such perturbation: an infeasible case
            pert = Perturbation(s, seed, notes={"infeasible": str(exc)})
        cases.append(Case(task, s, seed, inputs[task], pert, coupling, avoid, whole_dmp))
    return cases


def error_row(case: Case, error: str) -> dict:
    """The row of a case that produced no outcome (its run raised, or its worker died)."""
    return {"task": case.task, "set": case.set, "seed": case.seed, "success": False,
            "reason": "error", "error": error}


def _run_case(case: Case) -> dict:
    """Run one case in a worker; never raises (a crash is a failed row with its error)."""
    try:
        return run_case(case)
    except Exception as exc:
        log.exception("case %s failed", case.key)
        return error_row(case, f"{type(exc).__name__}: {exc}")


def run_cases(cases: list[Case], workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, run: Callable[[Case], dict] = _run_case,
              on_row: Callable[[int, dict], None] | None = None, retries: int = RETRIES) -> list[dict]:
    """Run ``cases`` locally (processes) or on the Dask scheduler at ``scheduler``; rows in case order.

    Parameters
    ----------
    cases
        The cases to run.
    workers
        Local processes (default: one per CPU); ``1`` runs the cases in this process.
    scheduler
        A Dask scheduler address (``tcp://host:port``); the cases run on its workers.
    progress
        Show a tqdm bar.
    run
        The function run per case (must be picklable by reference for processes and Dask).
    on_row
        Called in this process with ``(index, row)`` as each case finishes, in completion order.
    retries
        Further runs of a case whose worker died (Dask ``retries=``; locally the case is rerun
        alone) before it is reported as an error row.

    Returns
    -------
    list of dict
        One row per case, every :data:`COLUMNS` key present.
    """
    from tqdm import tqdm

    bar = tqdm(total=len(cases), desc="validate", unit="case", disable=not progress)
    rows: dict[int, dict] = {}

    def emit(i: int, row: dict) -> None:
        rows[i] = {**{k: "" for k in COLUMNS}, **row}
        if on_row is not None:
            on_row(i, rows[i])
        bar.update()

    try:
        if scheduler:
            _run_dask(cases, scheduler, run, emit, retries)
        elif workers == 1 or len(cases) <= 1:
            for i, case in enumerate(cases):
                emit(i, run(case))
        else:
            _run_local(cases, workers, run, emit, retries)
    finally:
        bar.close()
    return [rows[i] for i in range(len(cases))]


def _run_dask(cases, scheduler: str, run, emit, retries: int) -> None:
    """The cases on a Dask cluster; a case the cluster gave up on (e.g. ``KilledWorker``) is an error row."""
    from distributed import Client
    from distributed import as_completed as dask_completed

    try:
        client = Client(scheduler)
    except (OSError, ValueError) as exc:  # unreachable, or not an address
        raise field_error(ParameterError, "--scheduler", scheduler, f"no Dask scheduler there ({exc})") from None
    with client:
        futures = client.map(run, cases, pure=False, retries=retries)
        index = {f.key: i for i, f in enumerate(futures)}
        for fut in dask_completed(futures):
            i = index[fut.key]
            try:
                row = fut.result()
            except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker: the case is an error row
                log.error("case %s: %s", cases[i].key, exc)
                row = error_row(cases[i], f"{type(exc).__name__}: {exc}")
            emit(i, row)


def _run_local(cases, workers: int | None, run, emit, retries: int) -> None:
    """The cases in a process pool, at most ``workers`` in flight, so that a dying worker process
    (a ``BrokenProcessPool``) implicates only the cases then running: each of those is rerun alone,
    up to ``retries`` more times, and otherwise reported as an error row; the rest go on."""
    todo = deque(range(len(cases)))
    while todo:
        for i in _pool_pass(cases, todo, workers, run, emit):
            died = 1
            while _pool_pass(cases, deque([i]), 1, run, emit):
                died += 1
                if died > retries:
                    emit(i, error_row(cases[i], f"BrokenProcessPool: the worker process died in {died} runs"))
                    break


def _pool_pass(cases, todo: deque, workers: int | None, run, emit) -> list[int]:
    """Run the indices of ``todo`` (popped as submitted) in one pool; the indices in flight when the
    pool broke (empty if it did not)."""
    width = workers or os.cpu_count() or 1
    pool = ProcessPoolExecutor(max_workers=width)
    running: dict = {}
    try:
        while todo or running:
            while todo and len(running) < width:
                i = todo.popleft()
                running[pool.submit(run, cases[i])] = i
            wait(running, return_when=FIRST_COMPLETED)
            broken = []
            for fut in [f for f in running if f.done()]:
                i = running.pop(fut)
                exc = fut.exception()
                if isinstance(exc, BrokenProcessPool):
                    broken.append(i)
                elif isinstance(exc, Exception):  # e.g. a result that does not pickle
                    emit(i, error_row(cases[i], f"{type(exc).__name__}: {exc}"))
                else:
                    emit(i, fut.result())  # a BaseException (KeyboardInterrupt) propagates
            if broken:
                broken += running.values()
                log.error("a worker process died running case(s) %s", [cases[j].key for j in broken])
                return sorted(broken)
        return []
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def write_csv(rows: list[dict], path: Path) -> Path:
    """``rows`` as a CSV of :data:`COLUMNS` at ``path``, replaced atomically (a reader never sees half)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)
    return path


def _num(v) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _column(rows: list[dict], key: str) -> list[float]:
    """The numbers of ``key`` in ``rows`` (missing, empty and NaN cells left out)."""
    values = [_num(r.get(key)) for r in rows]
    return [v for v in values if not math.isnan(v)]


def _cell(value: float, scale: float = 1.0, digits: int = 1) -> str:
    return "-" if math.isnan(value) else f"{scale * value:.{digits}f}"


def summarize(rows: list[dict]) -> list[dict]:
    """One row per (task, set): n, successes, rate, mean/max final cube error, run times."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        groups.setdefault((r["task"], r["set"]), []).append(r)
    out = []
    for (task, s), rs in groups.items():
        ok = sum(bool(r["success"]) for r in rs)
        feasible = [r for r in rs if r.get("feasible", True) not in (False, "False")]
        errs, sim, wall, reach, pointing = (_column(feasible, c) for c in (
            "cube_error_max", "sim_seconds", "wall_seconds", "reach_position_error", "reach_pointing_error_deg"))
        out.append({
            "task": task, "set": s, "n": len(rs), "successes": ok, "infeasible": len(rs) - len(feasible),
            "rate": ok / len(feasible) if feasible else math.nan,
            "cube_error_mean": sum(errs) / len(errs) if errs else math.nan,
            "cube_error_max": max(errs) if errs else math.nan,
            "reach_error_mean": sum(reach) / len(reach) if reach else math.nan,
            "reach_error_max": max(reach) if reach else math.nan,
            "pointing_error_max_deg": max(pointing) if pointing else math.nan,
            "sim_seconds": sum(sim) / len(sim) if sim else math.nan,
            "wall_seconds": sum(wall) / len(wall) if wall else math.nan,
            "realtime_factor": sum(sim) / sum(wall) if wall and sum(wall) > 0 else math.nan,
        })
    return out


def markdown(summary: list[dict]) -> str:
    """The summary as a Markdown table (the rate is over the feasible cases; "-" where a number
    does not apply, e.g. cube errors of reach, reach errors of the pushing tasks)."""
    head = ("| task | set | success | infeasible | rate | cube error mean [mm] | cube error max [mm] "
            "| reach error mean [mm] | reach error max [mm] | pointing error max [deg] "
            "| sim [s] | wall [s] | real-time factor |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    lines = []
    for r in summary:
        lines.append(f"| {r['task']} | {r['set']} | {r['successes']}/{r['n'] - r['infeasible']} | {r['infeasible']} "
                     f"| {_cell(r['rate'], 100, 0)}{'' if math.isnan(r['rate']) else ' %'} "
                     f"| {_cell(r['cube_error_mean'], 1000)} | {_cell(r['cube_error_max'], 1000)} "
                     f"| {_cell(r['reach_error_mean'], 1000)} | {_cell(r['reach_error_max'], 1000)} "
                     f"| {_cell(r['pointing_error_max_deg'])} "
                     f"| {_cell(r['sim_seconds'])} | {_cell(r['wall_seconds'])} | {_cell(r['realtime_factor'], 1, 2)} |")
    return head + "\n".join(lines) + "\n"


def write_tables(rows: list[dict], out: Path) -> tuple[Path, Path]:
    """``results.csv`` and ``summary.md`` in ``out``."""
    out = Path(out)
    csv_path = write_csv(rows, out / "results.csv")
    md = out / "summary.md"
    md.write_text(markdown(summarize(rows)))
    return csv_path, md
