"""Section ``soak``: many consecutive task simulations in one process, and its memory.

One reach demonstration is recorded and learned, then ``tasks.execution.execute`` runs it N times
(default 200; ``--soak-runs`` or ``DRAKE_DMP_SOAK_RUNS``) through the Python API, each run's
outcome dropped before the next, as a long-lived worker does.  The resident set size is read after
each run; the goal is that it stays within 10 % of its level after the first 20 runs.
"""

from __future__ import annotations

import logging
import os
import time

DEFAULT_RUNS = 200
WARMUP = 20
TOLERANCE = 0.10
log = logging.getLogger("drake_dmp.bench")


def rss_mb() -> float:
    """This process's resident set size [MB] (psutil if present, else /proc/self/statm)."""
    try:
        import psutil

        return psutil.Process().memory_info().rss / 2**20
    except ImportError:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def soak(runs: int | None = None, task: str = "reach") -> dict:
    from drake_dmp.station.scenario import load_scenario
    from drake_dmp.tasks.demonstrator import record
    from drake_dmp.tasks.execution import execute, learn

    runs = runs or int(os.environ.get("DRAKE_DMP_SOAK_RUNS", DEFAULT_RUNS))
    scenario = load_scenario("default")
    demo = record(task, scenario, 0).demo
    model = learn(demo, task)
    rss, walls, failures = [rss_mb()], [], 0
    for k in range(1, runs + 1):
        t0 = time.perf_counter()
        out = execute(task, scenario, model, demo)
        failures += not out.success
        del out
        walls.append(time.perf_counter() - t0)
        rss.append(rss_mb())
        log.info("soak run %d/%d: RSS %.1f MB, %.1f s", k, runs, rss[-1], walls[-1])
    base = rss[min(WARMUP, runs)]
    later = rss[min(WARMUP, runs):]
    growth = max(later) / base - 1.0
    result = {"task": task, "runs": runs, "rss_mb": [round(v, 1) for v in rss], "wall_seconds": walls,
              "failures": failures, "baseline_mb": base, "max_after_baseline_mb": max(later),
              "growth": growth, "met": runs > WARMUP and growth <= TOLERANCE}
    result["table"] = table(result)
    return result


def table(result: dict) -> str:
    rss = result["rss_mb"]
    step = max(1, len(rss) // 20)
    marks = sorted(set(range(0, len(rss), step)) | {min(WARMUP, len(rss) - 1), len(rss) - 1})
    head = (f"Soak: {result['runs']} consecutive {result['task']} simulations in one process "
            f"({result['failures']} failed), RSS after each run:")
    lines = [head, "  run  RSS [MB]"]
    lines += [f"  {k:4d}  {rss[k]:8.1f}" for k in marks]
    verdict = "met" if result["met"] else "NOT met"
    lines.append(f"  after run {min(WARMUP, result['runs'])}: {result['baseline_mb']:.1f} MB, largest later "
                 f"{result['max_after_baseline_mb']:.1f} MB ({100 * result['growth']:+.1f} %); goal <= "
                 f"{100 * TOLERANCE:.0f} %: {verdict}")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    print(soak()["table"])
