"""What a task run's view shows besides the scene: the paths, a caption, a time link.

* :func:`draw_paths` draws the demonstration's endpoint path, the DMP's planned one (its rollout
  from the run's actual start, what the Diagram tracks) and the executed one as tubes
  (:func:`drake_dmp.station.visualization.draw_tube`);
* :func:`run_caption` is the caption's text (task, perturbation, outcome) shown in the 3-D scene
  by :func:`drake_dmp.station.visualization.show_caption`, live and in the replays;
* :func:`dress_html` adds to a ``Meshcat.StaticHtml()`` page the caption as text that is not
  drawn (the page's title and a hidden element, for search and tests; the caption is shown
  once, in the scene) and a script that honours ``?t=SECONDS`` in the page's address: the
  animation is paused at that time, so a link (or a headless browser's screenshot) can show one
  moment.

The camera is framed by :func:`drake_dmp.station.camera.frame_station` when the station is built.
"""

from __future__ import annotations

import html
import re

import numpy as np

from ..errors import ParameterError, field_error
from ..station.visualization import draw_growing_tube, draw_tube, show_caption

PATHS = "/drake_dmp/paths"
#: name -> (RGBA, legend text, tube radius [m]): the demonstration dark grey; the DMP's plan orange
#: and thinner, so that the executed path (cyan) covers it where the arm tracks it.
PATH_STYLE = {"demonstration": ((0.15, 0.15, 0.15, 1.0), "demonstration", 0.003),
              "plan": ((1.0, 0.5, 0.0, 1.0), "DMP (planned)", 0.002),
              "dmp": ((0.0, 0.75, 0.95, 1.0), "DMP (executed)", 0.003)}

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


def path_legend(names) -> list[tuple]:
    """The caption's legend entries ``(rgba, text)`` of the paths ``names`` (keys of :data:`PATH_STYLE`)."""
    return [PATH_STYLE[name][:2] for name in names]


def draw_paths(meshcat, **paths) -> list[tuple]:
    """Draw endpoint paths in ``meshcat``: ``demonstration=(T, 3)``, ``plan=(T, 3)``, ``dmp=(T, 3)``
    (positions in the world frame, metres; ``None`` skips one).

    Parameters
    ----------
    meshcat : pydrake.geometry.Meshcat
        The Meshcat that records (or shows) the run.
    **paths : numpy.ndarray or None
        Keys of :data:`PATH_STYLE`.

    Returns
    -------
    list of tuple
        The legend entries ``(rgba, text)`` of the drawn paths (:func:`path_legend`), for the
        caption and :func:`dress_html`.
    """
    for name in paths:
        if name not in PATH_STYLE:
            raise field_error(ParameterError, "paths", name, f"must be one of {tuple(PATH_STYLE)}")
    drawn = [name for name, points in paths.items()
             if points is not None and draw_tube(meshcat, f"{PATHS}/{name}", points, PATH_STYLE[name][0],
                                                 PATH_STYLE[name][2])]
    return path_legend(drawn)


def dress_html(page: str, title: str | None = None, lines=(), legend=()) -> str:
    """``page`` (a ``Meshcat.StaticHtml()`` text) with the ``?t=`` seek script and, when ``title``
    or ``lines`` are given, the caption as text that is not drawn: the page's ``<title>`` and a
    hidden ``#drake-dmp-title`` element holding ``title``, then ``lines`` and the texts of the
    ``legend`` entries ``(rgba, text)``, one ``<p>`` each (escaped)."""
    end = page.rfind("</body>")
    if end < 0:
        raise field_error(ParameterError, "page", page[:40], "is not a Meshcat HTML page (no </body>)")
    parts = []
    if title or lines or legend:
        rows = ([title] if title else []) + [str(x) for x in lines] + [text for _, text in legend]
        parts.append('<div id="drake-dmp-title" hidden>' + "".join(f"<p>{html.escape(r)}</p>" for r in rows)
                     + "</div>\n")
    parts.append(SEEK_SCRIPT)
    page = page[:end] + "".join(parts) + page[end:]
    if title:
        page = re.sub(r"<title>.*?</title>", lambda _: f"<title>{html.escape(str(title))}</title>", page, count=1)
    return page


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


def dress_run(meshcat, outcome, demonstration=None, perturbation=None, planned=None, recorded: bool = False) -> dict:
    """Draw a task run's paths and its caption (:func:`run_caption`, :func:`show_caption`) in
    ``meshcat`` (live, or recorded); return the keyword arguments of
    :func:`drake_dmp.reports.replay.write_html` that put the same caption in the replay's text.

    Parameters
    ----------
    meshcat : pydrake.geometry.Meshcat
        The Meshcat that recorded (or shows) the run.
    outcome : Outcome
        What :func:`drake_dmp.tasks.execution.execute` returned (its log holds the executed path).
    demonstration, planned : numpy.ndarray or None
        The demonstration's endpoint positions ``(T, 3)`` in the world frame, and the DMP's
        planned ones (``execute``'s ``on_plan``).
    perturbation : Perturbation or None
        The run's perturbation, named in the caption.
    recorded : bool
        ``meshcat``'s published recording holds the run: the executed path grows with the motion
        in it (:func:`~drake_dmp.station.visualization.draw_growing_tube`); it is published again.

    Returns
    -------
    dict
        ``title``, ``lines`` and ``legend`` for ``write_html``.
    """
    legend = draw_paths(meshcat, demonstration=demonstration, plan=planned)
    if outcome.log is not None:
        executed = outcome.log.endpoint
        meshcat.Delete(f"{PATHS}/dmp")  # an earlier run's pieces
        rgba, _, radius = PATH_STYLE["dmp"]
        if draw_growing_tube(meshcat, f"{PATHS}/dmp", executed.t, executed.positions, rgba, radius,
                             recorded=recorded):
            legend += path_legend(["dmp"])
        if recorded:
            meshcat.PublishRecording()
    title, lines = run_caption(outcome, perturbation)
    show_caption(meshcat, title, lines, legend)
    return {"title": title, "lines": lines, "legend": legend}


def announce_run(meshcat, task: str, demonstration=None, perturbation=None, planned=None) -> None:
    """Before a live run of ``task``: its caption, the outcome still to come, the demonstration's
    path and (once ``execute`` calls ``on_plan``) the DMP's planned one; :func:`dress_run`
    completes them when the run is over."""
    title, lines = run_caption(None, perturbation, task)
    show_caption(meshcat, title, lines, draw_paths(meshcat, demonstration=demonstration, plan=planned))
