"""Block diagrams of the DMP and the station: DOT always, SVG when Graphviz's ``dot`` is present.

:func:`reference_diagrams` builds the committed diagrams (``dmp``, ``dmp_axes``, ``station``) from
fixed inputs: the DMP fitted on the thesis's 3.1.1 "nonlinear" position and "euler_nonlinear"
orientation demonstrations, and the station of the default scenario.  :func:`stale_files` names
the DOT files of a folder that differ from them (SVG output depends on the Graphviz version, so
only DOT is compared); ``drake-dmp diagrams [--check]`` is the command.

Drake names the nodes of a Graphviz string by system id (``s17``, ``cluster17diagram`` ...), and
ids count every system the process has created, so the raw string depends on what ran before;
and it lists connections in an unspecified order.  :func:`diagram_dot` renumbers the ids in order
of appearance (nodes come first, in the order systems were added) and sorts the edges, which
makes the DOT deterministic.
"""

from __future__ import annotations

import logging
import re
import shutil
import subprocess
from pathlib import Path

from ..demonstrations.thesis import thesis_demo
from ..demonstrations.types import Demonstration
from ..dmp.learn import fit
from ..station.builder import build_station
from ..systems.builder import build_dmp_diagram

log = logging.getLogger(__name__)

# Drake's id-bearing Graphviz identifiers: digraph _17, cluster17diagram, clusters17in, s17, s17in ...
_ID = re.compile(r"(?<![A-Za-z0-9_])(_|clusters|cluster|s)(\d+)(?=in\b|out\b|diagram\b|subsystems\b|\b|:)")
_ADDRESS = re.compile(r"0x[0-9a-fA-F]{6,}")


def diagram_dot(diagram, max_depth: int | None = None) -> str:
    """``diagram.GetGraphvizString(max_depth)`` with system ids renumbered from 1 (deterministic)."""
    text = diagram.GetGraphvizString(max_depth=max_depth)
    numbering: dict[str, int] = {}

    def renumber(match: re.Match) -> str:
        number = numbering.setdefault(match.group(2), len(numbering) + 1)
        return f"{match.group(1)}{number}"

    text = _ADDRESS.sub("0x0", _ID.sub(renumber, text))
    return "\n".join(_sort_edge_runs(text.splitlines())) + "\n"


def _sort_edge_runs(lines: list[str]) -> list[str]:
    """Sort each run of consecutive edge lines: Drake emits connections in an unspecified order."""
    out, run = [], []
    for line in lines + [""]:
        if " -> " in line:
            run.append(line)
            continue
        out.extend(sorted(run))
        run = []
        out.append(line)
    return out[:-1]


def export_diagram(diagram, path_stem, max_depth: int | None = None) -> list[Path]:
    """Write ``<path_stem>.dot`` and, when ``dot`` is on the PATH, ``<path_stem>.svg``."""
    stem = Path(path_stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    dot_path = stem.with_suffix(".dot")
    dot_path.write_text(diagram_dot(diagram, max_depth))
    written = [dot_path]
    dot = shutil.which("dot")
    if dot is None:
        log.info("graphviz 'dot' not found: wrote %s only", dot_path)
        return written
    svg_path = stem.with_suffix(".svg")
    subprocess.run([dot, "-Tsvg", str(dot_path), "-o", str(svg_path)], check=True,
                   capture_output=True, timeout=120)
    written.append(svg_path)
    return written


def _dmp_model(orientation: str):
    position = thesis_demo("nonlinear")
    rotation = thesis_demo("euler_nonlinear", n_samples=position.t.size)
    demo = Demonstration(position.t, position.positions, rotation.orientations, position.position_columns)
    return fit(demo, n_basis=20, rotation_basis=20, orientation=orientation)


def reference_diagrams() -> dict[str, tuple[object, int | None]]:
    """``{stem: (diagram, max_depth)}`` of the committed diagrams."""
    return {"dmp": (build_dmp_diagram(_dmp_model("matrix"), goal_port=True), None),
            "dmp_axes": (build_dmp_diagram(_dmp_model("axes"), goal_port=True), None),
            "station": (build_station(), 1)}


def stale_files(diagrams: dict[str, tuple[object, int | None]], folder) -> list[Path]:
    """The ``<stem>.dot`` files in ``folder`` that are missing or differ from ``diagrams``."""
    folder = Path(folder)
    return [folder / f"{stem}.dot" for stem, (diagram, depth) in diagrams.items()
            if not (folder / f"{stem}.dot").exists()
            or (folder / f"{stem}.dot").read_text() != diagram_dot(diagram, depth)]
