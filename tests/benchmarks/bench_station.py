"""Real-time factor of the default station (Baxter, 2 cubes, diff IK on both arms) per contact option.

Run on demand (not collected by pytest):  ``python tests/benchmarks/bench_station.py [--repeats 3]``.
Each run simulates ``--duration`` seconds of the left endpoint tracing a 5 cm circle (8 cm/s) with
the cubes resting on the table, and reports the median real-time factor (simulated / wall time).
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import time

import numpy as np
from pydrake.math import RigidTransform

from drake_dmp.station import load_scenario
from drake_dmp.station.run import StationRun

OPTIONS = {
    "hydroelastic": {"contact_model": "hydroelastic"},
    "point (corner spheres)": {"contact_model": "point"},
}


def one_run(contact: dict, time_step: float, approximation: str, ik_period: float, duration: float) -> float:
    s = load_scenario("default")
    for k, v in contact.items():
        setattr(s.plant, k, v)
    s.plant.time_step, s.plant.discrete_contact_approximation = time_step, approximation
    s.control.diff_ik_period = ik_period
    run = StationRun.make(s)
    X0 = run.station.initial_endpoint_pose("left")
    w, t, dt = 2 * np.pi / 4.0, 0.0, 0.05
    start = time.perf_counter()
    while t < duration - 1e-9:
        p = X0.translation() + [0.05 * np.sin(w * t), -0.05 * (1 - np.cos(w * t)), 0.0]
        run.fix("baxter.left.X_WE_desired", RigidTransform(X0.rotation(), p))
        t += dt
        run.advance(t)
    return duration / (time.perf_counter() - start)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=4.0)
    ap.add_argument("--time-steps", type=float, nargs="+", default=[0.002, 0.005])
    ap.add_argument("--approximations", nargs="+", default=["lagged", "sap"])
    ap.add_argument("--ik-period", type=float, default=0.01)
    args = ap.parse_args(argv)
    print(f"{'contact':<24}{'dt [ms]':>8}{'approx':>8}  median RTF  (runs)")
    for (name, contact), dt, approx in itertools.product(OPTIONS.items(), args.time_steps, args.approximations):
        rtfs = [one_run(contact, dt, approx, args.ik_period, args.duration) for _ in range(args.repeats)]
        print(f"{name:<24}{1e3 * dt:>8.1f}{approx:>8}  {statistics.median(rtfs):>10.2f}  "
              f"({', '.join(f'{r:.2f}' for r in rtfs)})", flush=True)


if __name__ == "__main__":
    main()
