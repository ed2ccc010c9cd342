"""Meshcat HTML replays (the thesis's videos, figures 3.21/3.24/3.27): self-contained offline files.

A run is visualised with a headless :class:`pydrake.geometry.Meshcat`; its recording (started
before and published after the simulation) is written with ``Meshcat.StaticHtml()`` so the file
plays back in any browser without a server.  What the page shows besides the scene (paths, a
title, a time link) comes from :mod:`.views`.
"""

from __future__ import annotations

import logging
from pathlib import Path

from .views import dress_html

log = logging.getLogger(__name__)


def new_meshcat():
    """A headless Meshcat server for one recording."""
    from pydrake.geometry import Meshcat

    return Meshcat()


def write_html(meshcat, path, title: str | None = None, lines=(), legend=()) -> Path:
    """Write the published recording of ``meshcat`` as one offline HTML file.

    The page plays the recording; ``?t=SECONDS`` after its address pauses it at that time, and
    ``title``/``lines``/``legend`` fill a title box (see :func:`.views.dress_html`).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dress_html(meshcat.StaticHtml(), title, lines, legend))
    log.info("wrote %s", path)
    return path


def write_diagram(diagram, path) -> list[Path]:
    """The Graphviz DOT of ``diagram`` (and an SVG when the ``dot`` program is installed)."""
    import shutil
    import subprocess

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(diagram.GetGraphvizString(max_depth=2))
    out = [path]
    if shutil.which("dot"):
        svg = path.with_suffix(".svg")
        subprocess.run(["dot", "-Tsvg", str(path), "-o", str(svg)], check=True, timeout=60)
        out.append(svg)
    return out
