"""The figure of a validation sweep: success rate per task and perturbation set, and the cube errors.

:func:`plot_sweep` takes the sweep's plain rows (dicts with ``task``, ``set``, ``success``,
``feasible``, ``cube_error_max``, as :func:`drake_dmp.tasks.execution.run_case` returns them or
as read back from ``results.csv`` by :func:`read_rows`) and draws a heat map of the success rate
(over the feasible cases, as the Markdown summary counts them; cells of sets a task does not run
stay grey) beside box plots of the final cube errors per task and set (reach moves no cube).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from matplotlib.colors import LinearSegmentedColormap
from matplotlib.figure import Figure

RATE_COLOURS = LinearSegmentedColormap.from_list("rate", ["#c0392b", "#f4d03f", "#27ae60"])
TRUE = ("true", "1", "yes")


def _flag(value, default: bool) -> bool:
    if value is None or value == "":
        return default
    return value if isinstance(value, bool) else str(value).strip().lower() in TRUE


def _number(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def read_rows(path) -> list[dict]:
    """The rows of a sweep's ``results.csv`` (cells as text; :func:`plot_sweep` reads them)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def success_rates(rows) -> tuple[list[str], list[str], np.ndarray, np.ndarray, np.ndarray]:
    """``(tasks, sets, rate, successes, feasible)``: per task (row) and set (column) the success
    rate over the feasible cases (NaN where the set did not run or no case was feasible) and the
    counts behind it, in the order the rows name them."""
    tasks = list(dict.fromkeys(r["task"] for r in rows))
    sets = list(dict.fromkeys(r["set"] for r in rows))
    ok = np.zeros((len(tasks), len(sets)))
    n = np.zeros_like(ok)
    for r in rows:
        if _flag(r.get("feasible"), True):
            i, j = tasks.index(r["task"]), sets.index(r["set"])
            n[i, j] += 1
            ok[i, j] += _flag(r.get("success"), False)
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(n > 0, ok / n, np.nan)
    return tasks, sets, rate, ok, n


def cube_errors(rows) -> dict[tuple[str, str], list[float]]:
    """``(task, set) -> final cube errors [m]`` of the feasible cases that moved a cube."""
    out: dict[tuple[str, str], list[float]] = {}
    for r in rows:
        e = _number(r.get("cube_error_max"))
        if _flag(r.get("feasible"), True) and np.isfinite(e):
            out.setdefault((r["task"], r["set"]), []).append(e)
    return out


def plot_sweep(rows, path, title: str | None = None) -> Path:
    """Write the sweep figure (PNG) of ``rows`` to ``path``.

    Parameters
    ----------
    rows : list of dict
        One per case: ``task``, ``set``, ``success``, optional ``feasible`` and ``cube_error_max``
        (metres; values may be text, as in ``results.csv``).
    path : str or pathlib.Path
        The image file to write.
    title : str or None
        The figure's title (default: the number of cases).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    rows = list(rows)
    tasks, sets, rate, ok, n = success_rates(rows)
    errors = cube_errors(rows)
    fig = Figure(figsize=(6.0 + 0.9 * len(sets) + 0.35 * len(errors), 1.2 + 0.55 * max(len(tasks), 4)),
                 layout="constrained")
    ax_rate, ax_err = fig.subplots(1, 2, width_ratios=[max(len(sets), 1), max(len(errors), 2) * 0.6])
    ax_rate.set_facecolor("0.93")  # sets a task does not run
    image = ax_rate.imshow(np.ma.masked_invalid(rate), cmap=RATE_COLOURS, vmin=0.0, vmax=1.0, aspect="auto")
    for i in range(len(tasks)):
        for j in range(len(sets)):
            if n[i, j]:
                ax_rate.text(j, i, f"{100 * rate[i, j]:.0f} %\n{ok[i, j]:.0f}/{n[i, j]:.0f}", ha="center",
                             va="center", fontsize=8)
    ax_rate.set_xticks(range(len(sets)), sets, rotation=30, ha="right")
    ax_rate.set_yticks(range(len(tasks)), tasks)
    ax_rate.set_title("success rate (feasible cases)")
    fig.colorbar(image, ax=ax_rate, shrink=0.8, format=lambda v, _: f"{100 * v:.0f} %")
    if errors:
        keys = sorted(errors, key=lambda k: (tasks.index(k[0]), sets.index(k[1])))
        ax_err.boxplot([1000.0 * np.asarray(errors[k]) for k in keys], showmeans=True)
        ax_err.set_xticks(range(1, len(keys) + 1), [f"{t}\n{s}" for t, s in keys], rotation=30, ha="right",
                          fontsize=8)
        ax_err.set_ylabel("final cube error [mm]")
        ax_err.set_ylim(bottom=0.0)
        ax_err.grid(axis="y", alpha=0.3)
    else:
        ax_err.text(0.5, 0.5, "no cube moved", ha="center", va="center", transform=ax_err.transAxes)
        ax_err.set_axis_off()
    ax_err.set_title("cube to target centre")
    fig.suptitle(title or f"validation sweep: {len(rows)} cases")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path
