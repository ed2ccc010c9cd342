"""The exact DMP Diagram's cold call split into its build and its run, for interleaving two trees.

``PYTHONPATH=TREE python tests/benchmarks/diagram_build.py TREE [REPEATS]`` prints one JSON object of
medians (ms, ``time.perf_counter``, default 9 repeats, the variants and ``model.rollout(samples=500)``
timed round-robin) per basis count (100, 800) and variant of
``simulate_dmp(model, 1.0, 500, integrator="exact", ...)``:

* ``cold``: the whole call after the kept runs are cleared (as the benchmark's ``... cold`` rows,
  which also time the clearing);
* ``build``: the part of it that builds the Diagram (``DmpDiagram`` or the open-loop Diagram) and
  its ``Simulator``;
* ``run``: ``cold`` minus ``build`` (initialise, step, read the log, map it);
* ``kept``: the call repeated (the kept run reset and run again);
* ``api``: ``model.rollout(samples=500)``.

Run it alternately on the two trees (one made with ``git archive``) to compare them under the
same load.
"""

import collections
import json
import statistics
import sys
import time

TREE = sys.argv[1] if len(sys.argv) > 1 else "."
REPEATS = int(sys.argv[2]) if len(sys.argv) > 2 else 9
sys.path[:0] = [TREE, TREE + "/tests/benchmarks"]  # the imports below come from that tree

import bench_common as bc
import bench_ours as ours

from drake_dmp.systems import simulate

VARIANTS = {"exact": {}, "exact goal": {"goal_port": True}, "exact phase-stop": {"phase_stop_gain": 1.0},
            "exact live": {"goal_port": True, "phase_stop_gain": 1.0}}
_build = [0.0]


def _timed(fn):
    def call(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            _build[0] += time.perf_counter() - t0
    return call


simulate._logged_run = _timed(simulate._logged_run)  # DmpDiagram + Simulator
simulate.open_loop_diagram = _timed(simulate.open_loop_diagram)


def main() -> None:
    demo = bc.translation_demo()
    out = {}
    for n in (100, 800):
        model = ours.fit(demo.t, demo.positions, n)
        model.rollout(samples=500)
        rows = collections.defaultdict(list)
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            model.rollout(samples=500)
            rows["api"].append(time.perf_counter() - t0)
            for name, options in VARIANTS.items():
                simulate.clear_cache()
                _build[0] = 0.0
                t0 = time.perf_counter()
                simulate.simulate_dmp(model, 1.0, 500, integrator="exact", **options)
                total = time.perf_counter() - t0
                rows[f"{name} cold"].append(total)
                rows[f"{name} build"].append(_build[0])
                rows[f"{name} run"].append(total - _build[0])
                t0 = time.perf_counter()
                simulate.simulate_dmp(model, 1.0, 500, integrator="exact", **options)
                rows[f"{name} kept"].append(time.perf_counter() - t0)
        out.update({f"n={n} {key}": statistics.median(values) * 1e3 for key, values in rows.items()})
    print(json.dumps(out))


if __name__ == "__main__":
    main()
