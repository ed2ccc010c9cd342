"""Per-step cost of the exact DmpDiagram with inputs, in one process.

``PYTHONPATH=TREE python tests/benchmarks/diagram_steps.py TREE`` prints, per basis count (100,
800), microseconds per step (process time, medians of 15 runs of 500 steps): ``model.rollout``
per sample, the Simulator's floor (one discrete ``AffineSystem`` and a log sink), and for
phase stopping and for the live Diagram (goal input and phase stopping) the Simulator on the
Diagram alone, on the Diagram with its log (``log_period``), and the kept ``simulate_dmp`` run.
"""

import sys
import time

TREE = sys.argv[1] if len(sys.argv) > 1 else "."
sys.path[:0] = [TREE, TREE + "/tests/benchmarks"]  # the imports below come from that tree

import bench_common as bc
import bench_ours as ours
import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import AffineSystem, LogVectorOutput

from drake_dmp.systems import simulate
from drake_dmp.systems.builder import build_dmp_diagram

DT = 1 / 499
VARIANTS = {"phase-stop": {"phase_stop_gain": 1.0}, "live": {"goal_port": True, "phase_stop_gain": 1.0}}


def per_step(simulator, root) -> float:
    times = []
    for _ in range(15):
        context = simulator.get_mutable_context()
        root.SetDefaultContext(context)
        context.SetTime(0.0)
        simulator.Initialize()
        t0 = time.process_time()
        simulator.AdvanceTo(1.0)
        times.append(time.process_time() - t0)
    return float(np.median(times)) / 499 * 1e6


def main() -> None:
    builder = DiagramBuilder()
    affine = builder.AddSystem(AffineSystem(0.99 * np.eye(6), np.zeros((6, 0)), np.zeros(6), np.eye(6),
                                            np.zeros((6, 0)), np.zeros(6), DT))
    LogVectorOutput(affine.get_output_port(), builder, DT)
    floor = builder.Build()
    demo = bc.translation_demo()
    for n in (100, 800):
        model = ours.fit(demo.t, demo.positions, n)
        api = []
        for _ in range(15):
            t0 = time.process_time()
            model.rollout(samples=500)
            api.append(time.process_time() - t0)
        row = {"model.rollout per sample": float(np.median(api)) / 500 * 1e6,
               "floor (AffineSystem + sink)": per_step(Simulator(floor), floor)}
        for name, options in VARIANTS.items():
            diagram = build_dmp_diagram(model, duration=1.0, time_step=DT, step="exact", **options)
            row[f"{name} updates"] = per_step(Simulator(diagram), diagram)
            diagram = build_dmp_diagram(model, duration=1.0, time_step=DT, step="exact", log_period=DT, **options)
            row[f"{name} with its log"] = per_step(Simulator(diagram), diagram)

            def run(m=model, o=options):
                return simulate.simulate_dmp(m, 1.0, 500, integrator="exact", **o)
            run()
            kept = []
            for _ in range(15):
                t0 = time.process_time()
                run()
                kept.append(time.process_time() - t0)
            row[f"{name} simulate_dmp kept"] = float(np.median(kept)) / 499 * 1e6
        print(f"n={n}: " + "; ".join(f"{k} {v:.1f}" for k, v in row.items()))


if __name__ == "__main__":
    main()
