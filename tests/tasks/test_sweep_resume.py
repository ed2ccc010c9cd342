"""Nothing lost: an interrupted sweep resumes with the missing cases only; a dying worker process
costs no case; a resume that contradicts the sweep is refused."""

import csv
import os
from dataclasses import dataclass

from drake_dmp.cli import main
from drake_dmp.tasks.validate import run_cases

from .conftest import SWEEP, data_rows

PLAN = {("reach", "start", seed) for seed in range(3)}


def keys(folder):
    return [(r["task"], r["set"], int(r["seed"])) for r in csv.DictReader((folder / "results.csv").open())]


def test_killed_sweep_resumes_only_the_missing_cases(local_sweep):
    folder, at_kill, code = local_sweep
    print(f"rows at the kill: {len(at_kill)}; after the resume: {len(data_rows(folder))}")
    assert 1 <= len(at_kill) < len(PLAN) and code == 0
    found = keys(folder)
    assert sorted(found) == sorted(PLAN)  # every case, each once
    assert set(at_kill) <= set(data_rows(folder))  # the rows written before the kill are kept as they were
    assert "| reach | start |" in (folder / "summary.md").read_text()


def test_resume_refuses_contradicting_arguments(local_sweep, capsys, tmp_path):
    folder, _, _ = local_sweep
    before = (folder / "results.csv").read_text()
    assert main(["validate", "--resume", str(folder), "--seeds", "5"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--seeds=5" in err and "seeds=3" in err
    assert main(["validate", "--resume", str(folder), "--tasks", "reach", "--sets", "corners"]) == 2
    assert "--sets=corners" in capsys.readouterr().err
    assert main(["validate", "--resume", str(folder), "--whole-dmp"]) == 2
    assert "--whole-dmp=True" in capsys.readouterr().err
    # the same arguments are no contradiction: nothing left to run
    assert main(["validate", "--resume", str(folder), *SWEEP]) == 0
    assert (folder / "results.csv").read_text() == before
    # a new sweep into a sweep's directory would mix their rows
    assert main(["validate", *SWEEP, "--out", str(folder)]) == 2
    assert "--resume" in capsys.readouterr().err
    assert main(["validate", "--resume", str(tmp_path)]) == 2
    assert "no sweep there" in capsys.readouterr().err


@dataclass(frozen=True)
class FakeCase:
    task: str
    set: str
    seed: int

    @property
    def key(self):
        return (self.task, self.set, self.seed)


def die_on_seed_2(case):
    if case.seed == 2:
        os._exit(3)  # the worker process dies (as on a segfault or an OOM kill)
    return {"task": case.task, "set": case.set, "seed": case.seed, "success": True}


def test_a_dying_worker_process_loses_no_case():
    cases = [FakeCase("reach", "start", seed) for seed in range(6)]
    seen = []
    rows = run_cases(cases, workers=2, progress=False, run=die_on_seed_2, on_row=lambda i, r: seen.append(i))
    assert sorted(seen) == list(range(6))  # each case reported once
    assert [r["success"] for r in rows] == [True, True, False, True, True, True]
    assert rows[2]["reason"] == "error" and "died in 3 runs" in rows[2]["error"]


def succeed(case):
    return {"task": case.task, "set": case.set, "seed": case.seed, "success": True, "reason": ""}


def test_resume_reruns_error_rows_without_duplicates(tmp_path):
    from drake_dmp.tasks.sweep_store import run_pending
    from drake_dmp.tasks.validate import COLUMNS, error_row, write_csv

    cases = [FakeCase("reach", "start", seed) for seed in range(3)]
    blank = dict.fromkeys(COLUMNS, "")
    write_csv([{**blank, **succeed(cases[0])},
               {**blank, **error_row(cases[1], "BrokenProcessPool: the worker process died in 3 runs")}],
              tmp_path / "results.csv")
    ran, said = [], []

    def run(case):
        ran.append(case.seed)
        return succeed(case)

    rows = run_pending(tmp_path, cases, workers=1, progress=False, say=said.append, run=run)
    assert sorted(ran) == [1, 2]  # the error row's case again, the missing one; not the done one
    assert keys(tmp_path) == [c.key for c in cases]  # each case once, in plan order
    assert all(r["success"] and not r["error"] for r in rows)
    assert "1 of them after an error" in said[0]
    assert run_pending(tmp_path, cases, workers=1, progress=False, run=run) and sorted(ran) == [1, 2]
