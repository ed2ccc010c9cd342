"""The validation sweep: task x perturbation set x seed, run in parallel.

Each case is independent and deterministic (its seed fixes the perturbation, and the
demonstration of each task is recorded once, with the sweep's ``demo_seed``, before the sweep), so
the same seed gives the same result whichever worker runs it.  Cases run in local processes
(:class:`concurrent.futures.ProcessPoolExecutor`) by default, or on a Dask cluster when a scheduler
address is given; a tqdm bar shows progress.  The results are a CSV file (one row per case) and a
Markdown table (one row per task and set: success rate, final cube errors, run time).
"""

from __future__ import annotations

import csv
import logging
import math
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from ..errors import ParameterError, field_error
from .execution import run_case
from .perturbations import FIXED_CASES, SETS, TASK_SETS

log = logging.getLogger(__name__)

COLUMNS = ("task", "set", "seed", "success", "feasible", "reason", "cube_error_max", "cube_error_mean",
           "reach_position_error", "reach_pointing_error_deg",
           "sim_seconds", "wall_seconds", "realtime_factor", "warnings", "error")


@dataclass(frozen=True)
class Case:
    task: str
    set: str
    seed: int
    model: str          # path of the learned model (JSON) of the task's demonstration
    demo: str           # path of that demonstration (NPZ), for the scene it was recorded in
    scenario: str = "default"
    coupling: bool = False  # phase stopping (Ijspeert et al. 2013), ``--phase-stop``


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


def _run_case(case: Case) -> dict:
    """Run one case in a worker; never raises (a crash is a failed row with its error)."""
    try:
        return run_case(case)
    except Exception as exc:
        log.exception("case %s failed", case)
        return {"task": case.task, "set": case.set, "seed": case.seed, "success": False,
                "reason": "error", "error": f"{type(exc).__name__}: {exc}"}


def run_cases(cases: list[Case], workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, run: Callable[[Case], dict] = _run_case) -> list[dict]:
    """Run ``cases`` locally (processes) or on the Dask scheduler at ``scheduler``; rows in case order."""
    from tqdm import tqdm

    bar = tqdm(total=len(cases), desc="validate", unit="case", disable=not progress)
    rows: dict[int, dict] = {}
    if scheduler:
        from distributed import Client
        from distributed import as_completed as dask_completed

        with Client(scheduler) as client:
            futures = client.map(run, cases, pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            for fut in dask_completed(futures):
                rows[index[fut.key]] = fut.result()
                bar.update()
    elif workers == 1 or len(cases) <= 1:
        for i, case in enumerate(cases):
            rows[i] = run(case)
            bar.update()
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(run, case): i for i, case in enumerate(cases)}
            for fut in as_completed(futures):
                rows[futures[fut]] = fut.result()
                bar.update()
    bar.close()
    return [{**{k: "" for k in COLUMNS}, **rows[i]} for i in range(len(cases))]


def write_csv(rows: list[dict], path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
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
