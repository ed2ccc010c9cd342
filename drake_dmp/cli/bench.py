"""``drake-dmp bench``: run the benchmark harness of a source checkout.

The benchmarks compare drake-dmp with pydmps and movement_primitives (the ``[bench]`` extra) and
time the station; they live in ``tests/benchmarks/`` of the repository, outside the installed
package, so this handler looks for ``tests/benchmarks/run.py`` in the current directory, then
next to the package's source (an editable install or running from the checkout), and runs its
``main(argv)``.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

HARNESS = Path("tests") / "benchmarks" / "run.py"


def find_harness(cwd: Path | None = None) -> Path:
    """The harness ``run.py``; ``FileNotFoundError`` (one line, saying where it looked) if absent."""
    candidates = [(cwd or Path.cwd()) / HARNESS, Path(__file__).resolve().parents[2] / HARNESS]
    for path in candidates:
        if path.is_file():
            return path
    raise FileNotFoundError(
        f"benchmark harness {HARNESS} not found in {candidates[0].parents[2]} nor {candidates[1].parents[2]}; "
        "the benchmarks run from a source checkout: clone the repository, pip install '.[bench]' "
        "and run 'drake-dmp bench' from its root")


def harness_argv(args) -> list[str]:
    argv = []
    if getattr(args, "json", None):
        argv += ["--json", str(args.json)]
    if getattr(args, "plots", None):
        argv += ["--plots", str(args.plots)]
    if getattr(args, "quick", False):
        argv.append("--quick")
    if getattr(args, "only", None):
        argv += ["--only", *args.only]
    if getattr(args, "repeats", None) is not None:
        argv += ["--repeats", str(args.repeats)]
    if getattr(args, "blas_threads", None) is not None:
        argv += ["--blas-threads", str(args.blas_threads)]
    if getattr(args, "durations", None):
        argv += ["--durations", *map(str, args.durations)]
    if getattr(args, "verbose", False):
        argv.append("--verbose")
    return argv


def bench_command(args) -> int:
    """Handler of ``drake-dmp bench [--json FILE] [--quick] [--only SECTION ...]``."""
    path = find_harness()
    spec = importlib.util.spec_from_file_location("drake_dmp_bench_run", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return int(module.main(harness_argv(args)) or 0)


def add_parsers(sub) -> None:
    """The ``bench`` sub-command."""
    b = sub.add_parser("bench", help="benchmarks against pydmps and movement_primitives (needs the [bench] extra)")
    b.add_argument("--json", default=None, metavar="FILE")
    b.add_argument("--plots", default=None, metavar="DIR", help="also write figures into DIR")
    b.add_argument("--quick", action="store_true", help="fewer repeats, for a smoke run")
    b.add_argument("--only", nargs="+", default=None, help="sections to run")
    b.add_argument("--repeats", type=int, default=None, metavar="N", help="repeats per measurement (default 20)")
    b.add_argument("--blas-threads", type=int, default=None, metavar="N",
                   help="BLAS threads for every library (default 1; 0 keeps the environment's)")
    b.add_argument("--durations", nargs="+", default=None, metavar="SECONDS",
                   help="time spans of the demonstrations (default 1 and 10 s)")
    b.set_defaults(handler=bench_command)
