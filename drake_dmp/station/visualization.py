"""Meshcat for the station: optional, headless, and recordable to a self-contained HTML replay.

``StartMeshcat()`` serves on localhost without opening a browser, so it works on a headless CI
machine.  A recording (``meshcat.StartRecording()`` ... ``PublishRecording()``) is turned into one
offline HTML file by ``meshcat.StaticHtml()``.  Colours (illustration role): Baxter red and black
(from the model), table wood, target area green, cubes as in the scenario.
"""

from __future__ import annotations

import logging
from pathlib import Path

from pydrake.geometry import StartMeshcat
from pydrake.lcm import DrakeLcm
from pydrake.visualization import ApplyVisualizationConfig

from .camera import frame_station

log = logging.getLogger(__name__)


def start_meshcat():
    """A Meshcat server (headless; no browser is opened)."""
    meshcat = StartMeshcat()
    log.info("meshcat at %s", meshcat.web_url())
    return meshcat


#: Every Meshcat a station was visualized in, kept for the life of the process: a Meshcat must be
#: destroyed on the thread that made it, and the garbage collector frees a Diagram (and with it
#: the visualizer's Meshcat) on whichever thread it runs (decisions: "Long runs").
_MESHCATS = []


def add_meshcat(builder, station, meshcat):
    """The scenario's ``visualization`` (Drake's ``VisualizationConfig``) of the station in ``meshcat``.

    Only Meshcat: the LCM messages go to a null bus.  Returns the illustration visualizer.
    """
    if not any(m is meshcat for m in _MESHCATS):
        _MESHCATS.append(meshcat)
    ApplyVisualizationConfig(station.scenario.visualization, builder, plant=station.plant,
                             scene_graph=station.scene_graph, meshcat=meshcat, lcm=DrakeLcm("memq://null"))
    visualizer = builder.GetSubsystemByName("meshcat_visualizer(illustration)")
    station.systems["meshcat_visualizer"] = visualizer
    frame_station(meshcat, station)
    return visualizer


def start_recording(meshcat, set_visualizations_while_recording: bool = False) -> None:
    """Begin recording every frame the visualizer publishes."""
    meshcat.StartRecording(set_visualizations_while_recording=set_visualizations_while_recording)


def save_recording(meshcat, path: str | Path) -> Path:
    """Stop recording, publish it, and write the offline HTML replay to ``path``."""
    meshcat.StopRecording()
    meshcat.PublishRecording()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(meshcat.StaticHtml())
    log.info("wrote meshcat replay %s (%.1f kB)", path, path.stat().st_size / 1e3)
    return path
