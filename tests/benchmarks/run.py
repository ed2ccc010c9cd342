"""drake-dmp benchmark harness: ``python tests/benchmarks/run.py`` or ``drake-dmp bench``.

Sections (``--only`` picks some; default all but ``soak``): ``translation`` and ``pose`` (ours vs
pydmps and movement_primitives), ``scaling``, ``memory``, ``station`` (the contact options),
``tasks`` (real-time factor per task, and the plant-only limit), ``sweep`` (1 vs 2 workers),
``profile``, ``lasa`` (the LASA handwriting set, extra ``[lasa]``), ``obstacles`` (spheres on the
demonstrated paths, our coupling terms vs movement_primitives'), ``starts`` (feasible fraction of
the perturbed start poses) and ``soak`` (memory over many consecutive simulations).  Prints the
tables and the speed and accuracy goals marked met / not
met, and writes everything to ``--json FILE`` if asked.  See ``tests/benchmarks/README.md``.

Exit code 0 when the run completed (goals not met are reported, not failures); 2 when a needed
library is missing.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
try:  # the installed package if there is one, else the checkout this harness belongs to
    import drake_dmp  # noqa: F401
except ImportError:
    sys.path.insert(1, str(HERE.parent.parent))

SECTIONS = ("translation", "pose", "scaling", "memory", "station", "tasks", "sweep", "profile", "lasa", "obstacles",
            "starts", "soak")
DEFAULT_SECTIONS = SECTIONS[:-1]  # soak takes most of an hour: only with --only soak
DURATIONS = (1.0, 10.0)
log = logging.getLogger("drake_dmp.bench")


def _parser():
    p = argparse.ArgumentParser(prog="drake-dmp bench", description=__doc__.splitlines()[0])
    p.add_argument("--json", default=None, metavar="FILE")
    p.add_argument("--plots", default=None, metavar="DIR",
                   help="also write figures (speed vs accuracy, scaling, station) into DIR")
    p.add_argument("--quick", action="store_true", help="3 repeats instead of 20 and shorter station runs")
    p.add_argument("--only", nargs="+", default=None, choices=SECTIONS, metavar="SECTION",
                   help=f"sections to run, of {', '.join(SECTIONS)}")
    p.add_argument("--repeats", type=int, default=None, help="repeats per measurement (default 20, quick 3)")
    p.add_argument("--durations", "--duration", type=_seconds, nargs="+", default=list(DURATIONS), metavar="SECONDS",
                   help="time spans of the thesis demonstrations, each measured in full (default 1 s, as "
                        "thesis_demo, and 10 s, the span the issue's peer table was evidently measured on)")
    p.add_argument("--blas-threads", type=int, default=1, metavar="N",
                   help="BLAS/OpenMP threads for every library (default 1; 0 keeps the environment's)")
    p.add_argument("--soak-runs", type=int, default=None, metavar="N",
                   help="simulations of the soak section (default 200, or DRAKE_DMP_SOAK_RUNS)")
    p.add_argument("-v", "--verbose", action="store_true")
    return p


BLAS_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _pin_blas(threads: int) -> str:
    """Pin the BLAS thread pools before numpy loads; say what was done.

    On this shared 2-core machine a multi-threaded OpenBLAS turns a 4x4 ``scipy.linalg.expm``
    (normally ~10 us) into 1-20 ms whenever the other cores are busy (measured), so by default
    every library runs single-threaded, which is also what a sweep worker process gets.
    """
    if threads <= 0:
        return "environment"
    if "numpy" in sys.modules:
        return "environment (numpy was already imported; set OPENBLAS_NUM_THREADS yourself)"
    for var in BLAS_VARS:
        os.environ[var] = str(threads)
    return str(threads)


def _seconds(text: str) -> float:
    """A positive, finite number of seconds (argparse type: a bad value is a usage error, exit 2)."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (0 < value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number of seconds")
    return value


def _at(bc, duration: float, section, repeats: int) -> list[dict]:
    """``section(repeats)`` on the demonstrations spanning ``duration`` s; rows tagged with it."""
    bc.DURATION = duration
    try:
        return [{**row, "duration": duration} for row in section(repeats)]
    finally:
        bc.DURATION = DURATIONS[0]


def _run(name, fn, results):
    t0 = time.perf_counter()
    log.info("section %s ...", name)
    try:
        results[name] = fn()
    except Exception as exc:  # noqa: BLE001 - a section that cannot run is reported, the rest runs
        log.warning("section %s not measured: %s", name, exc)
        results.setdefault("not_measured", {})[name] = f"{type(exc).__name__}: {exc}"
    results.setdefault("section_seconds", {})[name] = round(time.perf_counter() - t0, 2)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if not logging.getLogger().handlers:
        logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                            format="%(levelname)s %(name)s: %(message)s")
    elif args.verbose:
        logging.getLogger().setLevel(logging.INFO)
    blas = _pin_blas(args.blas_threads)
    import bench_common as bc
    import bench_peers as peers

    durations = list(dict.fromkeys(args.durations))
    shim = peers.numpy_compat()
    missing = {k: v for k, v in peers.available().items() if v}
    sections = args.only or list(DEFAULT_SECTIONS)
    needs_peers = {"translation", "pose", "scaling", "lasa", "obstacles"} & set(sections)
    if missing and needs_peers:
        print("drake-dmp bench: error: peer libraries missing: "
              + "; ".join(f"{k} ({v})" for k, v in missing.items())
              + " -- install them with: pip install 'drake-dmp[bench]'", file=sys.stderr)
        return 2
    repeats = args.repeats or (3 if args.quick else 20)
    import drake_dmp

    results: dict = {"machine": bc.machine_info(), "repeats": repeats, "numpy_shim": shim,
                     "blas_threads": blas, "durations": durations,
                     "drake_dmp_path": str(Path(drake_dmp.__file__).parent),
                     "started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}

    import bench_dmp
    import bench_report as rep

    for name, section in (("translation", bench_dmp.translation), ("pose", bench_dmp.pose)):
        if name in sections:
            _run(name, lambda s=section: [row for d in durations for row in _at(bc, d, s, repeats)], results)
    if "scaling" in sections or "memory" in sections:
        import bench_scaling

        if "scaling" in sections:
            _run("scaling", lambda: bench_scaling.scaling(max(3, repeats // 2)), results)
        if "memory" in sections:
            _run("memory", bench_scaling.memory, results)
    if {"station", "tasks", "sweep"} & set(sections):
        import bench_tasks

        if "station" in sections:
            _run("station_contact", lambda: bench_tasks.station_contact(args.quick), results)
        if "tasks" in sections:
            _run("tasks", lambda: bench_tasks.tasks(args.quick), results)
        if "sweep" in sections:
            _run("sweep", lambda: bench_tasks.sweep(args.quick), results)
    if "profile" in sections:
        import bench_profile

        _run("profile", lambda: bench_profile.profile(calls=5 if args.quick else 20), results)
    if "lasa" in sections:
        import bench_lasa

        _run("lasa", bench_lasa.lasa, results)
    if "obstacles" in sections:
        import bench_obstacles

        _run("obstacles", bench_obstacles.obstacles, results)
    if "starts" in sections:
        import bench_starts

        _run("starts", lambda: bench_starts.starts(samples=16 if args.quick else 64), results)
    if "soak" in sections:
        import bench_soak

        _run("soak", lambda: bench_soak.soak(args.soak_runs), results)

    results["goals"] = rep.goals(results) + results.get("obstacles", {}).get("goals", [])
    _print(results, rep)
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(_plain(results), indent=1, default=str, allow_nan=False))
        print(f"\nwrote {path}")
    if args.plots:
        import bench_plots

        for fig in bench_plots.write_all(results, args.plots):
            print(f"wrote {fig}")
    return 0


def _plain(value):
    """JSON-safe copy: NaN/inf become null (strict JSON has no NaN), numpy scalars plain numbers."""
    import math

    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set)):
        return [_plain(v) for v in value]
    if hasattr(value, "item") and not hasattr(value, "__len__"):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _print(results, rep):
    m = results["machine"]
    print(f"drake-dmp benchmarks  ({results['started']}, {m['cpus']} cpus, load {m.get('load_avg_1min', '?')}, "
          f"medians of {results['repeats']} repeats, BLAS threads {results['blas_threads']}; pydmps {m['pydmps']}, movement_primitives "
          f"{m['movement-primitives']}, drake {m['drake']}, numpy {m['numpy']})")
    rows = results.get("translation", []) + results.get("pose", [])
    for duration in results["durations"]:
        these = [r for r in rows if r.get("duration") == duration]
        if these:
            print("\nDMP fit and 500-sample rollout (thesis nonlinear demo, 500 samples, "
                  f"t in [0, {duration:g}] s):")
            print(rep.dmp_table(these))
    if "scaling" in results:
        print("\nScaling (ours):")
        print(rep.scaling_table(results["scaling"]))
    if "memory" in results:
        print("\n" + rep.memory_line(results["memory"]))
    for key in ("station_contact", "tasks", "sweep", "obstacles", "starts", "soak"):
        if key in results and results[key].get("table"):
            print(f"\n{results[key]['table']}")
    if "profile" in results:
        for name, text in results["profile"].items():
            print(f"\nprofile, {name} (top by own time):\n{text.rstrip()}")
    if "lasa" in results:
        import bench_lasa

        print("\nLASA handwriting, 30 shapes (mean over shapes; 1000 samples each):")
        print(bench_lasa.table(results["lasa"]))
    for name, why in results.get("not_measured", {}).items():
        print(f"\nsection {name}: not measured ({why})")
    print("\nGoals (ratios ours/peer measured side by side in this run):")
    print(rep.goals_table(results["goals"]))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
