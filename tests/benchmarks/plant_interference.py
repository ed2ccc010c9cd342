"""How much Python work between the plant's steps slows the plant itself.

``PYTHONPATH=. python tests/benchmarks/plant_interference.py [--task push-one] [--repeats 2]``
executes the task once (default scene, demonstration seed 0), then replays its commands on the
plant alone (``bench_tasks.station_limit``, no Python system) and again with one Python system
that runs a fixed amount of numpy work at 400 Hz, the rate of the task's Python callbacks.  Prints,
alternated, each replay's CPU seconds, the Python work's own seconds and the rest (the plant and
the Simulator): the rest grows when the Python work evicts the plant's data and code from the
caches between steps.
"""

import argparse
import sys
import time

import bench_tasks  # this script's folder is first on sys.path
import numpy as np

from drake_dmp.station.scenario import load_scenario
from drake_dmp.systems.collectable import LeafSystem
from drake_dmp.tasks.demonstrator import record
from drake_dmp.tasks.execution import execute, learn

PERIOD = 0.0025


class PythonWork(LeafSystem):
    """Publishes every ``PERIOD`` s, doing the same numpy work each time; ``seconds`` sums its CPU time."""

    def __init__(self, loops: int):
        super().__init__()
        self.loops, self.seconds = loops, 0.0
        self.a = np.random.default_rng(0).random((20, 20))
        self.DeclarePeriodicPublishEvent(PERIOD, 0.0, self._work)

    def _work(self, context):
        t0 = time.process_time()
        for _ in range(self.loops):
            [np.sin(self.a) for _ in range(5)]
        self.seconds += time.process_time() - t0


def replay(scenario, out, loops: int) -> tuple[float, float]:
    """(CPU seconds of the replay, of which the Python work's) with ``loops`` of work (0: none)."""
    work = [PythonWork(loops)] if loops else []
    t0 = time.process_time()
    bench_tasks.station_limit(scenario, out.log, out.diagram.GetSubsystemByName("gripper_schedule"), work)
    return time.process_time() - t0, work[0].seconds if work else 0.0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="push-one")
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--loops", type=int, default=10, help="numpy loops per publish")
    args = p.parse_args(argv)
    scenario = load_scenario()
    rec = record(args.task, scenario, 0)
    out = execute(args.task, scenario, learn(rec.demo, args.task), rec.demo, segments=rec.segments)
    print(f"{args.task}: {out.sim_seconds:.1f} s simulated; replayed on the plant alone, CPU seconds")
    print(f"{'replay':24} {'total':>7} {'python':>7} {'rest':>7}")
    for _ in range(args.repeats):
        for loops in (0, args.loops):
            total, python = replay(scenario, out, loops)
            name = "plant alone" if not loops else f"+ python at {1 / PERIOD:.0f} Hz"
            print(f"{name:24} {total:7.2f} {python:7.2f} {total - python:7.2f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
