"""The sweep figure: success-rate heat map and cube-error box plots from plain rows or the CSV."""

import math

import numpy as np

from drake_dmp.reports.sweep_figures import cube_errors, plot_sweep, read_rows, success_rates
from drake_dmp.tasks.validate import write_csv


def _rows():
    rng = np.random.default_rng(0)
    rows = []
    for task, sets in (("reach", ("nominal", "corners")), ("push-one", ("nominal", "start", "cube")),
                       ("pick-place", ("nominal", "cube"))):
        for s in sets:
            for seed in range(4):
                moved = task != "reach"
                rows.append({"task": task, "set": s, "seed": seed, "success": seed != 3 or s == "nominal",
                             "feasible": not (task == "pick-place" and s == "cube" and seed == 0),
                             "cube_error_max": float(rng.uniform(0.005, 0.04)) if moved else None})
    return rows


def test_rates_count_feasible_cases_and_blank_sets_a_task_does_not_run():
    tasks, sets, rate, ok, n = success_rates(_rows())
    assert tasks == ["reach", "push-one", "pick-place"] and sets == ["nominal", "corners", "start", "cube"]
    assert rate[0, 0] == 1.0 and rate[0, 1] == 0.75 and math.isnan(rate[0, 2])
    assert (ok[2, 3], n[2, 3]) == (2, 3)  # the infeasible case is not counted
    assert ("reach", "nominal") not in cube_errors(_rows())


def test_figure_from_rows_and_from_the_csv(tmp_path):
    from PIL import Image

    rows = _rows()
    png = plot_sweep(rows, tmp_path / "sweep.png")
    again = plot_sweep(read_rows(write_csv(rows, tmp_path / "results.csv")), tmp_path / "from_csv.png")
    for path in (png, again):
        with Image.open(path) as im:
            pixels = np.asarray(im.convert("RGB"), dtype=float)
        assert pixels.shape[1] > 600 and pixels.std() > 20  # drawn, not blank
    from_csv = success_rates(read_rows(tmp_path / "results.csv"))[2]
    assert np.allclose(from_csv, success_rates(rows)[2], equal_nan=True)
