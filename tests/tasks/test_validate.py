"""The validation runner on a tiny sweep: local processes and a Dask LocalCluster; seeded."""

import pytest

from drake_dmp.station.scenario import load_scenario
from drake_dmp.tasks.demonstrator import record
from drake_dmp.tasks.execution import learn
from drake_dmp.tasks.validate import (
    make_cases,
    markdown,
    plan,
    run_cases,
    summarize,
    task_inputs,
    write_tables,
)


@pytest.fixture(scope="module")
def cases():
    scenario = load_scenario("default")
    rec = record("reach", scenario, seed=0)
    inputs = {"reach": task_inputs("reach", learn(rec.demo, "reach"), rec.demo, rec.segments, scenario)}
    return make_cases([("reach", "nominal", 0), ("reach", "start", 3)], inputs, scenario)


def test_plan_skips_sets_that_do_not_apply():
    p = plan(["reach", "push-one"], ["corners", "nominal"], 2)
    assert ("reach", "corners", 1) in p and ("push-one", "nominal", 0) in p
    assert not any(t == "push-one" and s == "corners" for t, s, _ in p)


def test_local_and_dask_give_the_same_rows(cases, tmp_path):
    from distributed import LocalCluster

    local = run_cases(cases, workers=2, progress=False)
    with LocalCluster(n_workers=2, processes=False, threads_per_worker=1, dashboard_address=None) as cluster:
        dask = run_cases(cases, scheduler=cluster.scheduler_address, progress=False)
    assert [r["seed"] for r in local] == [0, 3]
    assert local[0]["success"] is True
    for a, b in zip(local, dask):
        assert a["success"] == b["success"] and a["reach"] == b["reach"]
    csv_path, md = write_tables(local, tmp_path)
    assert csv_path.read_text().count("\n") == 3
    assert "| reach | nominal | 1/1 | 0 | 100 % |" in markdown(summarize(local)) == md.read_text()
