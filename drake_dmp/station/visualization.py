"""Meshcat for the station: optional, headless, and recordable to a self-contained HTML replay.

``StartMeshcat()`` serves on localhost without opening a browser, so it works on a headless CI
machine.  A recording (``meshcat.StartRecording()`` ... ``PublishRecording()``) is turned into one
offline HTML file by ``meshcat.StaticHtml()``.  Colours (illustration role): Baxter red and black
(from the model), table wood, target area green, cubes as in the scenario.

Besides the scene, two kinds of drawing that live sessions and replays share:

* :func:`draw_tube`: an endpoint path as a thin tube (``Meshcat.SetTriangleMesh``; WebGL draws
  ``SetLine`` one pixel wide whatever width is asked);
* :func:`show_caption`: a caption (title, lines, a colour legend) as a picture on a quad that
  rides with the camera (Meshcat has no text object); being part of the scene tree it is seen
  live and in the ``StaticHtml()`` replays.
"""

from __future__ import annotations

import logging
import tempfile
import textwrap
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont
from pydrake.geometry import Mesh, Rgba, StartMeshcat
from pydrake.lcm import DrakeLcm
from pydrake.math import RigidTransform
from pydrake.visualization import ApplyVisualizationConfig

from ..errors import ParameterError, field_error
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


TUBE_RADIUS = 0.003  # m
TUBE_SIDES = 6


def tube_mesh(points, radius: float = TUBE_RADIUS, sides: int = TUBE_SIDES) -> tuple[np.ndarray, np.ndarray]:
    """A tube of ``sides`` faces around the polyline ``points`` (N, 3): ``(vertices (3, N sides),
    faces (3, 2 (N - 1) sides))``, in the layout ``Meshcat.SetTriangleMesh`` takes."""
    p = np.asarray(points, dtype=float)
    keep = np.r_[True, np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-9]
    p = p[keep]
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2 or not np.all(np.isfinite(p)):
        raise field_error(ParameterError, "points", np.shape(points), "need (N >= 2, 3) finite, distinct points")
    tangent = np.gradient(p, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    normals = np.empty_like(p)
    ref = np.array([0.0, 0.0, 1.0]) if abs(tangent[0, 2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    for i, t in enumerate(tangent):  # carry the normal along the path (no twist where it turns)
        n = ref - (ref @ t) * t
        if np.linalg.norm(n) < 1e-6:
            n = np.cross(t, [1.0, 0.0, 0.0] if abs(t[0]) < 0.9 else [0.0, 1.0, 0.0])
        normals[i] = ref = n / np.linalg.norm(n)
    binormals = np.cross(tangent, normals)
    angles = 2.0 * np.pi * np.arange(sides) / sides
    ring = np.cos(angles)[None, :, None] * normals[:, None] + np.sin(angles)[None, :, None] * binormals[:, None]
    vertices = (p[:, None] + radius * ring).reshape(-1, 3)
    i, k = np.meshgrid(np.arange(len(p) - 1), np.arange(sides), indexing="ij")
    a, b = i * sides + k, i * sides + (k + 1) % sides
    c, d = a + sides, b + sides
    faces = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([b, d, c], -1).reshape(-1, 3)])
    return np.asfortranarray(vertices.T), np.asfortranarray(faces.T.astype(np.int32))


def draw_tube(meshcat, path: str, points, rgba, radius: float = TUBE_RADIUS) -> bool:
    """Draw the polyline ``points`` (N, 3) [m, world frame] at ``path`` as a :func:`tube_mesh` of
    colour ``rgba``; False (nothing drawn) while it has fewer than two distinct points."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(p) < 2 or not np.any(np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-9):
        return False
    vertices, faces = tube_mesh(p, radius)
    meshcat.SetTriangleMesh(path, vertices, faces, Rgba(*rgba))
    return True


GROW_PIECE = 0.25  # s of motion per piece of a growing path


def draw_growing_tube(meshcat, path: str, t, points, rgba, radius: float = TUBE_RADIUS,
                      recorded: bool = False, since: float = -np.inf) -> int:
    """Draw the timed polyline ``(t, points)`` at ``path`` as pieces ``path/000``, ``path/001``, ...
    of :data:`GROW_PIECE` seconds of ``t`` each (neighbours share a point); only the pieces that
    end at or after ``since`` are sent (a path being recorded sends its last piece again, not all
    of it).  Returns the number of pieces drawn.

    With ``recorded`` (``meshcat``'s recording holds the motion, stopped and not yet published,
    or published: publish again) each piece turns visible in the recording at the time of its
    first sample, so the replay's path grows with the motion.
    """
    t, p = np.asarray(t, dtype=float), np.asarray(points, dtype=float).reshape(-1, 3)
    starts = np.flatnonzero(np.diff(np.floor((t - t[0]) / GROW_PIECE), prepend=-1.0) > 0) if len(t) else []
    pieces = 0
    for k, i0 in enumerate(starts):
        i1 = starts[k + 1] + 1 if k + 1 < len(starts) else len(p)
        if t[i1 - 1] >= since and draw_tube(meshcat, f"{path}/{k:03d}", p[i0:i1], rgba, radius):
            pieces += 1
            if recorded:
                animation = meshcat.get_mutable_recording()
                frame = round(t[i0] * animation.frames_per_second())
                if frame > 0:
                    animation.SetProperty(0, f"{path}/{k:03d}", "visible", False)
                animation.SetProperty(frame, f"{path}/{k:03d}", "visible", True)
    return pieces


CAPTION = "/Cameras/default/rotated/<object>/drake_dmp_caption"  # a child of the camera: rides with it
#: The caption quad in the camera's frame (three.js: x right, y up, looking along -z) [m]: close to
#: the camera, so that nothing in the scene is in front of it, centred, its bottom edge just above
#: the bottom of a 75-degree view (the floor in front of the table); a picture pixel is
#: ``CAPTION_SCALE`` wide (the font about 15 screen pixels high in an 800-pixel view), the quad at
#: most ``CAPTION_MAX_WIDTH`` (about half of a 1280 x 800 view).
CAPTION_DEPTH = 0.3
CAPTION_BOTTOM = -0.215
CAPTION_SCALE = 3.9e-4
CAPTION_MAX_WIDTH = 0.40
CAPTION_FONT = 22  # px of the rendered picture
CAPTION_PAD = 10  # px
CAPTION_WRAP = 64  # characters: a longer line is wrapped (the quad would shrink the font to fit it)


def caption_picture(title: str, lines=(), legend=()):
    """The caption as a ``PIL.Image`` (RGBA): ``title`` in bold, the ``lines`` (wrapped at
    :data:`CAPTION_WRAP` characters), then for each ``(rgba, text)`` of ``legend`` a bar in that
    colour and its text."""
    font = ImageFont.load_default(size=CAPTION_FONT)
    rows = [(str(title), None, 1)] + [(row, None, 0) for x in lines
                                      for row in textwrap.wrap(str(x), CAPTION_WRAP, subsequent_indent="    ")]
    rows += [(str(text), rgba, 0) for rgba, text in legend]
    bar = 2 * CAPTION_FONT
    probe = ImageDraw.Draw(Image.new("RGBA", (1, 1)))
    widths = [probe.textlength(text, font=font) + (bar + CAPTION_PAD if rgba else 0) + 2 * bold
              for text, rgba, bold in rows]
    step = round(1.35 * CAPTION_FONT)
    size = (round(max(widths)) + 2 * CAPTION_PAD, step * len(rows) + 2 * CAPTION_PAD)
    picture = Image.new("RGBA", size, (250, 250, 250, 255))
    draw = ImageDraw.Draw(picture)
    for k, (text, rgba, bold) in enumerate(rows):
        x, y = CAPTION_PAD, CAPTION_PAD + k * step
        if rgba is not None:
            colour = tuple(round(255 * c) for c in rgba[:3])
            draw.rectangle((x, y + step // 2 - 3, x + bar, y + step // 2 + 3), fill=colour)
            x += bar + CAPTION_PAD
        draw.text((x, y), text, font=font, fill=(0, 0, 0, 255), stroke_width=bold, stroke_fill=(0, 0, 0, 255))
    return picture


def caption_size(picture) -> tuple[float, float]:
    """Width and height [m] of the caption quad showing ``picture``."""
    width = min(CAPTION_SCALE * picture.width, CAPTION_MAX_WIDTH)
    return width, width * picture.height / picture.width


def _quad_files(picture, folder: Path) -> Path:
    """An OBJ quad of :func:`caption_size` in its x-y plane, textured with ``picture`` (PNG, MTL)."""
    folder.mkdir(parents=True, exist_ok=True)
    picture.save(folder / "caption.png")
    # emissive only (no diffuse, no specular): the picture's colours whatever the scene's lights
    (folder / "caption.mtl").write_text("newmtl caption\nKa 0 0 0\nKd 0 0 0\nKs 0 0 0\nKe 1 1 1\nd 1\n"
                                        "map_Kd caption.png\nmap_Ke caption.png\n")
    w, h = (x / 2.0 for x in caption_size(picture))
    (folder / "caption.obj").write_text(
        "mtllib caption.mtl\nusemtl caption\n"
        f"v {-w} {-h} 0\nv {w} {-h} 0\nv {w} {h} 0\nv {-w} {h} 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
        "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")
    return folder / "caption.obj"


def show_caption(meshcat, title: str, lines=(), legend=(), folder=None):
    """Show the caption of :func:`caption_picture` in ``meshcat``'s scene, at the bottom of the view.

    Parameters
    ----------
    meshcat : pydrake.geometry.Meshcat
        The live or recording Meshcat; a second call replaces the caption (e.g. with the outcome).
    title, lines, legend
        As for :func:`caption_picture`.
    folder : path-like or None
        Where to keep the quad's OBJ, MTL and PNG (default: a temporary folder, removed once
        Meshcat has read them).

    Returns
    -------
    PIL.Image.Image
        The caption's picture.
    """
    picture = caption_picture(title, lines, legend)
    with tempfile.TemporaryDirectory(prefix="drake_dmp_caption_") as tmp:
        obj = _quad_files(picture, Path(tmp if folder is None else folder))
        meshcat.SetObject(CAPTION, Mesh(str(obj)))  # Meshcat keeps the files' contents
    meshcat.SetTransform(CAPTION, RigidTransform([0.0, CAPTION_BOTTOM + caption_size(picture)[1] / 2.0,
                                                  -CAPTION_DEPTH]))
    return picture
