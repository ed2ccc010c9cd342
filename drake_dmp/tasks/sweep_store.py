"""A sweep's directory: its parameters, its inputs and its results, so that nothing is lost.

``sweep.json`` holds the sweep's parameters (:class:`SweepParams`), ``scenario.yaml`` its scene,
``demos/<task>.npz`` (with ``.segments.json``) and ``models/<task>.json`` the recorded
demonstrations and their models; the cases of a run and of its resumption are built from these
files alike, so both run the same plan on the same inputs.  ``results.csv`` gets one row per case
as the case finishes (flushed); a resumed sweep runs only the cases not in it, and again those
whose row is an error row.  At the end the CSV is rewritten in plan order (atomically) and
``summary.md`` written from it.
"""

from __future__ import annotations

import csv
import dataclasses as dc
import json
import logging
import os
from collections.abc import Callable
from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed

from ..demonstrations.io import load_demonstration, save_demonstration
from ..errors import ParameterError
from ..station.scenario import load_scenario, scenario_from_yaml
from .demonstrator import load_segments, record, save_segments
from .execution import learn
from .validate import COLUMNS, Case, TaskInputs, make_cases, markdown, plan, run_cases, summarize, write_csv

log = logging.getLogger(__name__)
PARAMS, RESULTS, SUMMARY, SCENARIO = "sweep.json", "results.csv", "summary.md", "scenario.yaml"
_BOOLS = ("success", "feasible")
_NUMBERS = ("cube_error_max", "cube_error_mean", "reach_position_error", "reach_pointing_error_deg",
            "sim_seconds", "wall_seconds", "realtime_factor", "min_clearance")


@dc.dataclass(frozen=True)
class SweepParams:
    """What fixes a sweep's cases: its tasks, sets (None: all), seeds, phase stopping, the seed of
    the recorded demonstrations, the scenario they were recorded in, the obstacle coupling and
    whether push tasks run from perturbed starts as the whole-demonstration DMP."""

    tasks: tuple
    sets: tuple | None = None
    seeds: int = 3
    phase_stop: bool = False
    demo_seed: int = 0
    scenario: str = "default"
    avoid: bool = True
    whole_dmp: bool = False

    def plan(self) -> list[tuple[str, str, int]]:
        return plan(self.tasks, self.sets, self.seeds)


def prepare(out, params: SweepParams, say: Callable[[str], None] = log.info) -> list[Case]:
    """Start a sweep in ``out``: record and learn each task once, write the parameters and inputs.

    Refuses (:class:`ParameterError`) a directory that already holds a sweep, whose results it
    would mix with this one's.
    """
    out = Path(out)
    triples = params.plan()  # an empty sweep fails before anything is written
    if (out / PARAMS).exists() or _rows(out / RESULTS):
        raise ParameterError(f"--out={out}: holds a sweep already ({out / PARAMS}); continue it with "
                             f"--resume {out} or choose another --out")
    scenario = load_scenario(params.scenario)
    (out / "demos").mkdir(parents=True, exist_ok=True)
    (out / "models").mkdir(parents=True, exist_ok=True)
    (out / SCENARIO).write_text(yaml_dump_typed(scenario))
    for task in sorted({t for t, _, _ in triples}):
        say(f"recording and learning the {task} demonstration ...")
        rec = record(task, scenario, params.demo_seed)
        demo = save_demonstration(rec.demo, out / "demos" / f"{task}.npz")
        save_segments(rec.segments, f"{demo}.segments.json")
        learn(rec.demo, task).save(out / "models" / f"{task}.json")
    _write_atomic(out / PARAMS, json.dumps(dc.asdict(params), indent=1) + "\n")
    return _cases(out, params, triples)


def reopen(out, given: dict | None = None) -> list[Case]:
    """The cases of the sweep in ``out``, for resuming it.

    ``given`` maps parameter names (:class:`SweepParams` fields) to the values asked for now
    (None: not asked); one that contradicts the stored sweep is a :class:`ParameterError`.
    """
    out = Path(out)
    path = out / PARAMS
    try:
        stored = json.loads(path.read_text())
        params = SweepParams(**{k: tuple(v) if isinstance(v, list) else v for k, v in stored.items()})
    except FileNotFoundError:
        raise ParameterError(f"--resume={out}: no sweep there ({path} not found)") from None
    except (ValueError, TypeError) as exc:
        raise ParameterError(f"--resume={out}: {path} is not a sweep's parameters ({exc})") from None
    for name, value in (given or {}).items():
        have = getattr(params, name)
        if value is not None and (tuple(value) if isinstance(value, list) else value) != have:
            shown = " ".join(map(str, value)) if isinstance(value, (list, tuple)) else value
            raise ParameterError(f"--{name.replace('_', '-')}={shown}: contradicts the resumed sweep's "
                                 f"{name}={have} ({path}); drop it or start a new sweep with another --out")
    return _cases(out, params, params.plan())


def _cases(out: Path, params: SweepParams, triples) -> list[Case]:
    """The cases of ``triples`` with the inputs stored in ``out`` (each case carries them)."""
    text = (out / SCENARIO).read_text()
    scenario = scenario_from_yaml(text, str(out / SCENARIO))
    inputs = {}
    for task in sorted({t for t, _, _ in triples}):
        demo_path = out / "demos" / f"{task}.npz"
        segments = load_segments(f"{demo_path}.segments.json")
        inputs[task] = TaskInputs(task, (out / "models" / f"{task}.json").read_text(),
                                  load_demonstration(demo_path), tuple(segments) if segments else None, text)
    return make_cases(triples, inputs, scenario, coupling=params.phase_stop, avoid=params.avoid,
                      whole_dmp=params.whole_dmp)


def run_pending(out, cases: list[Case], workers: int | None = None, scheduler: str | None = None,
                progress: bool = True, say: Callable[[str], None] = log.info, run=None) -> list[dict]:
    """Run the cases of ``cases`` not yet in ``out``'s CSV, or there only as an error row (its run
    raised or its worker died: the row is replaced), appending each row as it finishes; then
    rewrite the CSV in plan order and write the summary.  Returns every row of the sweep (typed)."""
    out = Path(out)
    path = out / RESULTS
    rows = _rows(path)
    done = {k: r for k, r in rows.items() if not r.get("error")}
    write_csv(list(done.values()), path)  # drops a row cut short by a killed run, and error rows
    todo = [c for c in cases if c.key not in done]
    if rows:
        retried = len(rows) - len(done)
        say(f"resuming {out}: {len(cases) - len(todo)} of {len(cases)} cases done, running {len(todo)}"
            + (f" ({retried} of them after an error)" if retried else ""))
    with open(path, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")

        def append(_i: int, row: dict) -> None:
            writer.writerow(row)
            f.flush()
            os.fsync(f.fileno())

        extra = {} if run is None else {"run": run}
        run_cases(todo, workers=workers, scheduler=scheduler, progress=progress, on_row=append, **extra)
    rows = _rows(path)
    order = {c.key: k for k, c in enumerate(cases)}
    ordered = sorted(rows.values(), key=lambda r: order.get(_key(r), len(order)))
    write_csv(ordered, path)
    typed = [_typed(r) for r in ordered]
    _write_atomic(out / SUMMARY, markdown(summarize(typed)))
    return typed


def read_results(out) -> list[dict]:
    """The rows of ``out``'s CSV, typed (booleans, integers, floats; an empty cell is None)."""
    return [_typed(r) for r in _rows(Path(out) / RESULTS).values()]


def _key(row: dict) -> tuple[str, str, int]:
    return (row["task"], row["set"], int(row["seed"]))


def _rows(path: Path) -> dict:
    """The complete rows of the CSV at ``path`` by case key, as text; of duplicates the first that
    is not an error row (else the first)."""
    if not path.exists():
        return {}
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if any(r.get(k) is None for k in COLUMNS):
                continue  # cut short
            try:
                key = _key(r)
            except ValueError:
                continue
            if key not in rows or (rows[key].get("error") and not r.get("error")):
                rows[key] = r
    return rows


def _typed(row: dict) -> dict:
    out = dict(row)
    out["seed"] = int(row["seed"])
    for k in _BOOLS:
        out[k] = {"True": True, "False": False}.get(row[k], None if k == "success" else True)
    out["success"] = bool(out["success"])
    for k in _NUMBERS:
        out[k] = float(row[k]) if row[k] not in ("", None) else None
    return out


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
