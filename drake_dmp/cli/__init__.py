"""The ``drake-dmp`` command: argument parsing and dispatch only.

Each sub-command's work lives in its own layer (``handler`` below names the function, imported
lazily so that ``drake-dmp fit`` does not pay for pydrake).  Handlers take the parsed arguments
and return the exit code.  Any :class:`~drake_dmp.errors.DrakeDmpError` becomes one line on
stderr and exit code 2, without a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import DrakeDmpError

TASKS = ("reach", "push-one", "push-two", "pick-place")
ROLLOUT_METHODS = ("exact", "etd", "rk4", "thesis", "rk")  # drake_dmp.dmp.rollout.METHODS (a test checks)


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors in one line (exit 2), like data errors."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _floats(n_min: int, n_max: int | None = None):
    n_max = n_max or n_min

    def parse(text: str) -> tuple[float, ...]:
        try:
            vals = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of numbers")
        if not n_min <= len(vals) <= n_max:
            want = str(n_min) if n_min == n_max else f"{n_min} to {n_max}"
            raise argparse.ArgumentTypeError(f"{text!r} has {len(vals)} values, expected {want}")
        return vals

    return parse


def _counts(text: str) -> int | tuple[int, ...]:
    """``N`` or ``A,B,C`` (``fit --rotation-basis``: one count per Euler axis for ``--orientation axes``)."""
    try:
        vals = tuple(int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer N or three integers A,B,C")
    if len(vals) not in (1, 3):
        raise argparse.ArgumentTypeError(f"{text!r} has {len(vals)} values, expected 1 or 3")
    return vals[0] if len(vals) == 1 else vals


def _vector(text: str) -> tuple[float, ...]:
    return _floats(1, 3)(text)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="drake-dmp", description="Dynamic Movement Primitives as Drake systems, on a simulated Baxter.")
    p.add_argument("-v", "--verbose", action="store_true", help="log progress (INFO level)")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    # --- DMP core (handlers: drake_dmp.demonstrations.commands) -------------------------------
    f = sub.add_parser("fit", help="learn a DMP from a demonstration file")
    f.add_argument("demo", nargs="+", help="demonstration(s): .csv, .npz or a ROS bag (.bag file or ROS 2 bag"
                   " folder); several files are learned together (LWR over all their samples, thesis 2.9)")
    f.add_argument("-o", "--output", required=True, metavar="MODEL.json")
    f.add_argument("--basis", type=int, default=None, help="basis functions per position dimension")
    f.add_argument("--rotation-basis", type=_counts, default=None, metavar="N|A,B,C",
                   help="basis functions of the orientation DMP (axes: one count or three, alpha,beta,gamma)")
    f.add_argument("--orientation", choices=("matrix", "axes", "quaternion", "log_quaternion"), default="matrix")
    f.add_argument("--preset", choices=("default", "thesis"), default="default")
    f.add_argument("--scaling", choices=("per_axis", "goal_shift", "rotodilation"), default=None)
    f.add_argument("--topic", default=None, help="PoseStamped topic when DEMO is a bag")
    f.add_argument("--smooth", type=float, default=None, metavar="SECONDS",
                   help="Savitzky-Golay window for the derivatives (default: none)")
    f.add_argument("--regression", choices=("lwr", "global"), default=None,
                   help="weight regression: lwr (thesis 2.28, per basis) or global (joint ridge least "
                        "squares); default: the preset's")
    f.set_defaults(handler="drake_dmp.cli.dmp:fit_command")

    r = sub.add_parser("rollout", help="regenerate a motion from a learned model")
    r.add_argument("model", metavar="MODEL.json")
    r.add_argument("-o", "--output", required=True, metavar="OUT.csv")
    r.add_argument("--start", type=_vector, default=None, metavar="X,Y,Z")
    r.add_argument("--goal", type=_vector, default=None, metavar="X,Y,Z")
    r.add_argument("--start-quat", type=_floats(4), default=None, metavar="W,X,Y,Z")
    r.add_argument("--goal-quat", type=_floats(4), default=None, metavar="W,X,Y,Z")
    r.add_argument("--duration", type=float, default=None, metavar="SECONDS")
    r.add_argument("--samples", type=int, default=None, metavar="N")
    r.add_argument("--method", choices=ROLLOUT_METHODS, default=None,
                   help="integrator (default: 'exact' translation, 'etd' orientation; see dmp.rollout)")
    r.set_defaults(handler="drake_dmp.cli.dmp:rollout_command")

    # --- Baxter tasks (handlers: drake_dmp.tasks.commands) ------------------------------------
    s = sub.add_parser("simulate", help="run a task on the simulated Baxter; exit 0 on success, 1 on failure")
    s.add_argument("task", choices=TASKS)
    s.add_argument("--scenario", default=None, metavar="FILE")
    src = s.add_mutually_exclusive_group()
    src.add_argument("--demo", default=None, metavar="FILE")
    src.add_argument("--model", default=None, metavar="FILE")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--cube-xy", type=_floats(2), action="append", default=None, metavar="X,Y")
    s.add_argument("--target-xy", type=_floats(2), default=None, metavar="X,Y")
    s.add_argument("--start-offset", type=_floats(3, 6), default=None, metavar="DX,DY,DZ[,DROLL,DPITCH,DYAW]")
    s.add_argument("--html", default=None, metavar="FILE", help="write a Meshcat replay")
    s.add_argument("--figures", default=None, metavar="DIR",
                   help="write the thesis's figures of this run (paths.png, monitor.png) into DIR")
    s.add_argument("--json", action="store_true", help="print one JSON object with the outcome")
    s.add_argument("--phase-stop", action="store_true",
                   help="couple the tracking error into the DMP's phase (Ijspeert et al. 2013 phase stopping)")
    s.set_defaults(handler="drake_dmp.cli.tasks:simulate_command")

    d = sub.add_parser("demo", help="the main job: record, learn and replay push-one on the default scene")
    d.add_argument("--out", default="drake_dmp_demo", metavar="DIR")
    d.add_argument("--seed", type=int, default=0)
    d.set_defaults(handler="drake_dmp.cli.tasks:demo_command")

    v = sub.add_parser("validate", help="sweep tasks x perturbations x seeds in parallel")
    v.add_argument("--tasks", nargs="+", choices=TASKS, default=list(TASKS))
    v.add_argument("--workers", type=int, default=None)
    v.add_argument("--scheduler", default=None, metavar="ADDRESS", help="Dask scheduler (default: local processes)")
    v.add_argument("--seeds", type=int, default=3)
    v.add_argument("--sets", nargs="+", default=None, metavar="SET", help="perturbation sets (default: all)")
    v.add_argument("--out", default="validation", metavar="DIR")
    v.add_argument("--phase-stop", action="store_true", help="run every case with phase stopping (see simulate)")
    v.set_defaults(handler="drake_dmp.cli.tasks:validate_command")

    t = sub.add_parser("teleop", help="record a demonstration by driving the endpoint in Meshcat (sliders, keys, gamepad)")
    t.add_argument("--out", required=True, metavar="FILE", help="demonstration file (.csv or .npz)")
    t.add_argument("--scenario", default=None, metavar="FILE",
                   help="scenario name or YAML file (default: the default scene, as simulate)")
    t.add_argument("--side", default=None, choices=("left", "right"),
                   help="arm to drive (default: the arm simulate runs the tasks with on that scenario)")
    t.add_argument("--duration", type=float, default=None, help="simulated seconds (default: until stopped)")
    t.add_argument("--html", default=None, metavar="FILE", help="also write a Meshcat HTML replay")
    t.set_defaults(handler="drake_dmp.cli.tasks:teleop_command")

    # --- artefacts -----------------------------------------------------------------------------
    g = sub.add_parser("diagrams", help="regenerate the block diagrams in diagrams/")
    g.add_argument("--out", default="diagrams", metavar="DIR")
    g.add_argument("--check", action="store_true", help="exit 1 if the files in DIR are stale")
    g.set_defaults(handler="drake_dmp.reports.diagrams:diagrams_command")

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
    b.set_defaults(handler="drake_dmp.cli.bench:bench_command")
    return p


def _resolve(spec: str):
    module, _, name = spec.partition(":")
    return getattr(importlib.import_module(module), name)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    import logging

    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(_resolve(args.handler)(args) or 0)
    except DrakeDmpError as exc:
        print(f"drake-dmp {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        print(f"drake-dmp {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"drake-dmp {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
