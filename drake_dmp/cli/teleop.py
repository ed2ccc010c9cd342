"""``drake-dmp teleop``: record a demonstration by driving Baxter's endpoint in Meshcat.

It runs with ``simulate``'s defaults: the default scene and the arm its tasks use.
"""

from __future__ import annotations

import logging
import sys

log = logging.getLogger(__name__)


def teleop_command(args) -> int:
    """Handler of ``drake-dmp teleop --out FILE``: record one demonstration by hand in Meshcat."""
    from ..station.scenario import load_scenario
    from ..tasks.demonstrator import task_arm
    from ..tasks.teleop import TeleopConfig, TeleopRecorder

    scenario = load_scenario(args.scenario)
    side = args.side or task_arm(scenario)
    log.info("teleop: scenario %s, %s arm", args.scenario or "default", side)
    recorder = TeleopRecorder(args.scenario or "default", TeleopConfig(side=side))  # named in the caption
    print(f"open {recorder.meshcat.web_url()} ; press Escape or 'Stop recording' to finish", flush=True)
    result = recorder.record(args.duration, path=args.out, html=args.html)
    print(f"wrote {args.out}: {len(result.demo.t)} samples, {result.demo.t[-1]:.2f} s", flush=True)
    if sys.stdin.isatty():  # the view's caption says what was saved; the recorded path stays drawn
        input(f"the view stays on {recorder.meshcat.web_url()}; press Enter to exit ")
    return 0


def add_parsers(sub) -> None:
    """The ``teleop`` sub-command."""
    t = sub.add_parser("teleop", help="record a demonstration by driving the endpoint in Meshcat "
                                      "(sliders, keys, gamepad)")
    t.add_argument("--out", required=True, metavar="FILE", help="demonstration file (.csv or .npz)")
    t.add_argument("--scenario", default=None, metavar="FILE",
                   help="scenario name or YAML file (default: the default scene, as simulate)")
    t.add_argument("--side", default=None, choices=("left", "right"),
                   help="arm to drive (default: the arm simulate runs the tasks with on that scenario)")
    t.add_argument("--duration", type=float, default=None, help="simulated seconds (default: until stopped)")
    t.add_argument("--html", default=None, metavar="FILE", help="also write a Meshcat HTML replay")
    t.set_defaults(handler=teleop_command)

