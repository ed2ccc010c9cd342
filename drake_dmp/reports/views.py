"""What a replay shows besides the scene: the demonstrated and executed paths, a title, a time link.

* :func:`draw_paths` draws the demonstration's endpoint path next to the DMP's as thin tubes
  (``Meshcat.SetTriangleMesh``; WebGL draws ``SetLine`` one pixel wide whatever width is asked);
* :func:`show_caption` puts the run's caption (task, perturbation, outcome, the paths' legend) in
  the 3-D scene, as a picture on a quad that rides with the camera (Meshcat has no text object):
  it is seen live and, being part of the scene tree, in the ``StaticHtml()`` replays;
* :func:`dress_html` adds to a ``Meshcat.StaticHtml()`` page a title box (the same caption, as
  searchable text) and a script that honours ``?t=SECONDS`` in the page's address: the animation
  is paused at that time, so a link (or a headless browser's screenshot) can show one moment.

The camera is framed by :func:`drake_dmp.station.camera.frame_station` when the station is built.
"""

from __future__ import annotations

import html
import tempfile
from pathlib import Path

import numpy as np

from ..errors import ParameterError, field_error

PATHS = "/drake_dmp/paths"
#: name -> (RGBA, legend text); the demonstration dark grey, the DMP's executed path cyan.
PATH_STYLE = {"demonstration": ((0.15, 0.15, 0.15, 1.0), "demonstration"),
              "dmp": ((0.0, 0.75, 0.95, 1.0), "DMP (executed)")}
TUBE_RADIUS = 0.003  # m
TUBE_SIDES = 6

SEEK_SCRIPT = """<script>
(function () {  // drake-dmp: ?t=SECONDS pauses the recorded animation at that time
  var query = new URLSearchParams(window.location.search);
  if (!query.has("t")) { return; }
  var t = parseFloat(query.get("t"));
  var timer = setInterval(function () {
    var animator = window.viewer && window.viewer.animator;
    if (!animator || animator.actions.length === 0) { return; }
    clearInterval(timer);
    animator.pause();
    var at = isFinite(t) ? Math.max(0, Math.min(t, animator.duration)) : animator.duration;
    animator.seek(at);
    animator.display_progress(at);
  }, 20);
})();
</script>
"""
TITLE_STYLE = ("position:fixed;left:12px;top:10px;z-index:10;max-width:46vw;padding:6px 10px;"
               "font:15px/1.4 sans-serif;color:#111;background:rgba(255,255,255,0.82);"
               "border-radius:4px;pointer-events:none")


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


def draw_paths(meshcat, **paths) -> list[str]:
    """Draw endpoint paths in ``meshcat``: ``demonstration=(T, 3)``, ``dmp=(T, 3)`` (positions in
    the world frame, metres; ``None`` skips one).  Returns the legend lines for :func:`dress_html`.

    Parameters
    ----------
    meshcat : pydrake.geometry.Meshcat
        The Meshcat that records (or shows) the run.
    **paths : numpy.ndarray or None
        Keys of :data:`PATH_STYLE` (``demonstration``, ``dmp``).

    Returns
    -------
    list of str
        One HTML legend entry per drawn path (its colour and name).
    """
    from pydrake.geometry import Rgba

    legend = []
    for name, points in paths.items():
        if name not in PATH_STYLE:
            raise field_error(ParameterError, "paths", name, f"must be one of {tuple(PATH_STYLE)}")
        if points is None:
            continue
        rgba, text = PATH_STYLE[name]
        vertices, faces = tube_mesh(points)
        meshcat.SetTriangleMesh(f"{PATHS}/{name}", vertices, faces, Rgba(*rgba))
        colour = "#" + "".join(f"{round(255 * c):02x}" for c in rgba[:3])
        legend.append(f'<span style="color:{colour}">&#9473;&#9473;</span> {html.escape(text)}')
    return legend


def dress_html(page: str, title: str | None = None, lines=(), legend=()) -> str:
    """``page`` (a ``Meshcat.StaticHtml()`` text) with the ``?t=`` seek script and, when ``title``
    or ``lines`` are given, a title box: ``title`` in bold, then ``lines`` and ``legend`` entries
    (``lines`` are plain text, escaped; ``legend`` entries are HTML from :func:`draw_paths`)."""
    parts = []
    if title or lines or legend:
        rows = ([f"<b>{html.escape(title)}</b>"] if title else []) + [html.escape(str(x)) for x in lines]
        rows += list(legend)
        parts.append(f'<div id="drake-dmp-title" style="{TITLE_STYLE}">' + "<br>".join(rows) + "</div>\n")
    parts.append(SEEK_SCRIPT)
    end = page.rfind("</body>")
    if end < 0:
        raise field_error(ParameterError, "page", page[:40], "is not a Meshcat HTML page (no </body>)")
    return page[:end] + "".join(parts) + page[end:]


def describe_perturbation(perturbation) -> str:
    """One line naming a :class:`~drake_dmp.tasks.perturbations.Perturbation`: its set and what moved."""
    parts = []
    offset = np.asarray(perturbation.start_offset, dtype=float)
    if np.any(offset[:3]):
        parts.append("start moved by ({:+.1f}, {:+.1f}, {:+.1f}) cm".format(*(100.0 * offset[:3])))
    if np.any(offset[3:]):
        parts.append("turned by ({:+.1f}, {:+.1f}, {:+.1f}) deg".format(*np.degrees(offset[3:])))
    if perturbation.cubes_xy:
        parts.append("cubes at " + ", ".join(f"({x:.2f}, {y:.2f})" for x, y in perturbation.cubes_xy))
    if perturbation.target_xy is not None:
        parts.append("target at ({:.2f}, {:.2f})".format(*perturbation.target_xy))
    if perturbation.move is not None:
        fraction, dx, dy = perturbation.move
        what = perturbation.notes.get("moves", "scene")
        parts.append(f"{what} moved by ({100 * dx:+.1f}, {100 * dy:+.1f}) cm at {100 * fraction:.0f} % of the motion")
    for box in getattr(perturbation, "obstacles", ()):
        parts.append("box {2:.0f} x {3:.0f} x {4:.0f} cm at ({0:.2f}, {1:.2f})".format(box[0], box[1], *(100.0 * np.asarray(box[2:]))))
    return f"perturbation {perturbation.set}: " + ("; ".join(parts) or "none")


def run_caption(outcome, perturbation=None, task: str | None = None) -> tuple[str, list[str]]:
    """``(title, lines)`` of a task run, live and in its replay: the task, the perturbation and the
    outcome (``outcome=None``: the run of ``task`` is still going)."""
    lines = [] if perturbation is None else [describe_perturbation(perturbation)]
    if outcome is None:
        return task, lines + ["outcome: running ..."]
    verdict = "success" if outcome.success else f"FAILURE {outcome.reason}".rstrip()
    cubes = ", ".join(f"{c.name} {1000.0 * c.error_xy:.0f} mm" for c in outcome.cubes if c.error_xy is not None)
    lines.append(f"outcome: {verdict}" + (f" (cube to target: {cubes})" if cubes else ""))
    return outcome.task, lines


def dress_run(meshcat, outcome, demonstration=None, perturbation=None) -> dict:
    """Draw a task run's paths and its caption (:func:`run_caption`, :func:`show_caption`) in
    ``meshcat`` (live, or recorded); return the keyword arguments of
    :func:`drake_dmp.reports.replay.write_html` that put the same caption in the replay's title box.

    Parameters
    ----------
    meshcat : pydrake.geometry.Meshcat
        The Meshcat that recorded (or shows) the run.
    outcome : Outcome
        What :func:`drake_dmp.tasks.execution.execute` returned (its log holds the executed path).
    demonstration : numpy.ndarray or None
        The demonstration's endpoint positions ``(T, 3)`` in the world frame.
    perturbation : Perturbation or None
        The run's perturbation, named in the caption.

    Returns
    -------
    dict
        ``title``, ``lines`` and ``legend`` for ``write_html``.
    """
    executed = None if outcome.log is None else np.asarray(outcome.log.endpoint.positions)
    paths = {"demonstration": demonstration, "dmp": executed}
    legend = draw_paths(meshcat, **paths)
    title, lines = run_caption(outcome, perturbation)
    show_caption(meshcat, title, lines, [name for name, p in paths.items() if p is not None])
    return {"title": title, "lines": lines, "legend": legend}


def announce_run(meshcat, task: str, demonstration=None, perturbation=None) -> None:
    """Before a live run of ``task``: its caption, the outcome still to come, and the demonstration's
    path (:func:`dress_run` completes both when the run is over)."""
    draw_paths(meshcat, demonstration=demonstration)
    title, lines = run_caption(None, perturbation, task)
    show_caption(meshcat, title, lines, ["demonstration"] if demonstration is not None else [])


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


def caption_picture(title: str, lines=(), paths=()):
    """The caption as a ``PIL.Image`` (RGBA): ``title`` in bold, the ``lines``, then a legend entry
    (a bar in the path's colour, its name) for each of ``paths`` (keys of :data:`PATH_STYLE`)."""
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default(size=CAPTION_FONT)
    rows = [(str(title), None, 1)] + [(str(x), None, 0) for x in lines]
    rows += [(PATH_STYLE[name][1], PATH_STYLE[name][0], 0) for name in paths]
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


def show_caption(meshcat, title: str, lines=(), paths=(), folder=None):
    """Show the caption of :func:`caption_picture` in ``meshcat``'s scene, at the bottom of the view.

    Parameters
    ----------
    meshcat : pydrake.geometry.Meshcat
        The live or recording Meshcat; a second call replaces the caption (e.g. with the outcome).
    title, lines, paths
        As for :func:`caption_picture`.
    folder : path-like or None
        Where to keep the quad's OBJ, MTL and PNG (default: a temporary folder, removed once
        Meshcat has read them).

    Returns
    -------
    PIL.Image.Image
        The caption's picture.
    """
    from pydrake.geometry import Mesh
    from pydrake.math import RigidTransform

    picture = caption_picture(title, lines, paths)
    with tempfile.TemporaryDirectory(prefix="drake_dmp_caption_") as tmp:
        obj = _quad_files(picture, Path(tmp if folder is None else folder))
        meshcat.SetObject(CAPTION, Mesh(str(obj)))  # Meshcat keeps the files' contents
    meshcat.SetTransform(CAPTION, RigidTransform([0.0, CAPTION_BOTTOM + caption_size(picture)[1] / 2.0,
                                                  -CAPTION_DEPTH]))
    return picture
