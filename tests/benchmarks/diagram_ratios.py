"""The exact DMP Diagram against ``model.rollout`` in one process, for interleaving two trees.

``PYTHONPATH=TREE python tests/benchmarks/diagram_ratios.py TREE`` prints one JSON object:
``simulate_dmp(model, 1.0, 500, integrator="exact", ...)`` over ``model.rollout(samples=500)``
(process time, medians of 7) per variant, basis count (100, 800) and call kind (``cold``: the kept
runs cleared first, where the tree keeps any; ``warm``: the call repeated), and the api times in ms.
Run it alternately on the two trees (e.g. one made with ``git archive``) to compare them under the
same load.
"""

import json
import sys
import time

TREE = sys.argv[1] if len(sys.argv) > 1 else "."
sys.path[:0] = [TREE, TREE + "/tests/benchmarks"]  # the imports below come from that tree

import bench_common as bc
import bench_ours as ours
import numpy as np

from drake_dmp.systems import simulate

VARIANTS = {"exact": {}, "exact goal": {"goal_port": True}, "exact phase-stop": {"phase_stop_gain": 1.0},
            "exact live": {"goal_port": True, "phase_stop_gain": 1.0}}


def median_time(fn, repeats: int = 7, cold: bool = False) -> float:
    clear = getattr(simulate, "clear_cache", lambda: None)
    times = []
    for _ in range(repeats):
        if cold:
            clear()
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return float(np.median(times))


def main() -> None:
    demo, pose = bc.translation_demo(), bc.pose_demo()
    out = {}
    for n in (100, 800):
        models = (("translation", ours.fit(demo.t, demo.positions, n), list(VARIANTS)),
                  ("pose", ours.fit(pose.t, pose.positions, n, pose.rotations, orientation="log_quaternion"),
                   ["exact", "exact phase-stop"]))
        for section, model, variants in models:
            model.rollout(samples=500)
            api = median_time(lambda m=model: m.rollout(samples=500))
            for v in variants:
                def run(m=model, o=VARIANTS[v]):
                    return simulate.simulate_dmp(m, 1.0, 500, integrator="exact", **o)
                run()
                out[f"{section} {v} n={n} cold"] = median_time(run, cold=True) / api
                out[f"{section} {v} n={n} warm"] = median_time(run) / api
            out[f"{section} api n={n} ms"] = api * 1e3
    print(json.dumps(out))


if __name__ == "__main__":
    main()
