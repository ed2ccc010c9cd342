"""``drake-dmp diagrams [--out DIR] [--check]``: regenerate or check the block diagrams in diagrams/."""

from __future__ import annotations

import sys
from pathlib import Path


def diagrams_command(args) -> int:
    """Write every reference diagram into ``--out``; with ``--check`` write nothing and exit 1
    naming the stale DOT files."""
    from ..reports.diagrams import export_diagram, reference_diagrams, stale_files

    out = Path(args.out)
    diagrams = reference_diagrams()
    if args.check:
        stale = stale_files(diagrams, out)
        if stale:
            print(f"stale diagrams (run 'drake-dmp diagrams --out {out}'): {', '.join(map(str, stale))}",
                  file=sys.stderr)
            return 1
        print(f"diagrams in {out} are up to date ({', '.join(sorted(diagrams))})")
        return 0
    for stem, (diagram, depth) in diagrams.items():
        for path in export_diagram(diagram, out / stem, depth):
            print(path)
    return 0


def add_parsers(sub) -> None:
    """The ``diagrams`` sub-command."""
    g = sub.add_parser("diagrams", help="regenerate the block diagrams in diagrams/")
    g.add_argument("--out", default="diagrams", metavar="DIR")
    g.add_argument("--check", action="store_true", help="exit 1 if the files in DIR are stale")
    g.set_defaults(handler=diagrams_command)
