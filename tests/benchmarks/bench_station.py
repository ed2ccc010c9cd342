"""Station benchmark: speed and contact quality of the default scene for each contact option.

Run on demand (not collected by pytest), from the repository root::

    PYTHONPATH=. python tests/benchmarks/bench_station.py [--repeats 3] [--no-quality]

Speed: the default scene (Baxter, 2 cubes, diff IK on both arms) while the left endpoint traces a
5 cm circle (7.9 cm/s); the median real-time factor over ``--repeats`` runs, by wall clock and by
this process's CPU time (the machine is shared, so the CPU figure is the steadier one).
Quality (``tests/station/station_experiments.py``): cube drift over 10 s at rest, tracking error, grasp lift
and slip, push distance and tilt.  ``main(argv)`` prints the table and returns the rows.
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import sys
import time
from pathlib import Path

from drake_dmp.station import load_scenario
from drake_dmp.station.harness import StationHarness

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "station"))
import station_experiments as checks

CONTACT = {"hydroelastic": "hydroelastic_with_fallback", "point (corner spheres)": "point"}


def scenario_for(name: str, contact: str, time_step: float, approximation: str, ik_period: float):
    s = load_scenario(name)
    s.plant.contact_model, s.plant.time_step = contact, time_step
    s.plant.discrete_contact_approximation = approximation
    s.control.diff_ik_period = max(ik_period, time_step)
    return s


def real_time_factor(scenario, duration: float) -> tuple[float, float]:
    run = StationHarness.make(scenario)
    X0 = run.station.initial_endpoint_pose("left")
    t, dt = 0.0, 0.05
    wall, cpu = time.perf_counter(), time.process_time()
    while t < duration - 1e-9:
        run.fix("baxter.left.X_WE_desired", checks.circle_target(X0, t))
        t += dt
        run.advance(t)
    return duration / (time.perf_counter() - wall), duration / (time.process_time() - cpu)


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=4.0, help="simulated seconds per speed run")
    ap.add_argument("--time-steps", type=float, nargs="+", default=[0.005, 0.01])
    ap.add_argument("--approximations", nargs="+", default=["lagged", "sap"])
    ap.add_argument("--ik-period", type=float, default=0.01)
    ap.add_argument("--no-quality", action="store_true", help="speed only")
    args = ap.parse_args(argv)
    head = f"{'contact':<23}{'dt ms':>6}{'approx':>7}{'RTF wall':>9}{'RTF cpu':>8}"
    if not args.no_quality:
        head += f"{'drift mm':>9}{'rot deg':>8}{'track mm':>9}{'lift mm':>8}{'slip mm':>8}{'push mm':>8}{'tilt deg':>9}"
    print(head, flush=True)
    rows = []
    for (label, contact), dt, approx in itertools.product(CONTACT.items(), args.time_steps, args.approximations):
        default = scenario_for("default", contact, dt, approx, args.ik_period)
        speeds = [real_time_factor(default, args.duration) for _ in range(args.repeats)]
        row = {"contact": label, "time_step": dt, "approximation": approx,
               "rtf_wall": statistics.median(s[0] for s in speeds), "rtf_cpu": statistics.median(s[1] for s in speeds)}
        line = f"{label:<23}{1e3 * dt:>6.1f}{approx:>7}{row['rtf_wall']:>9.2f}{row['rtf_cpu']:>8.2f}"
        if not args.no_quality:
            one = scenario_for("one_cube", contact, dt, approx, args.ik_period)
            st, tr = checks.settling(default), checks.tracking(default)
            gr, pu = checks.grasp(one), checks.push(one)
            row.update(drift_mm=st.drift_mm, rotation_deg=st.rotation_deg, tracking_mm=tr.max_error_mm,
                       lift_mm=gr.lift_mm, slip_mm=gr.slip_mm, push_mm=pu.pushed_mm, tilt_deg=pu.tilt_deg)
            line += (f"{st.drift_mm:>9.4f}{st.rotation_deg:>8.4f}{tr.max_error_mm:>9.3f}{gr.lift_mm:>8.1f}"
                     f"{gr.slip_mm:>8.2f}{pu.pushed_mm:>8.1f}{pu.tilt_deg:>9.2f}")
        print(line, flush=True)
        rows.append(row)
    return rows


if __name__ == "__main__":
    main()
