"""Figures of the kinds in thesis chapter 3 (figs 3.1-3.15), with matplotlib's Agg backend.

Every function takes ``curves``: a mapping ``label -> motion`` (or a sequence of
``(label, motion)`` pairs), where a motion is anything with ``t`` and ``positions`` and/or
``orientations`` (a :class:`~drake_dmp.dmp.trajectory.PoseTrajectory`: a demonstration, a
rollout, a logged run's endpoint).  The first curve is drawn as the
reference (dots, like the thesis's "original" point clouds), the others as lines.  Each returns
a :class:`matplotlib.figure.Figure` (made without pyplot, rendered by Agg) and, given ``path``, also saves it as PNG.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..dmp import rotations
from ..errors import ParameterError, field_error

log = logging.getLogger(__name__)

AXIS_NAMES = ("x", "y", "z")
EULER_NAMES = ("alpha (z)", "beta (y)", "gamma (x)")


def _items(curves) -> list[tuple[str, object]]:
    items = list(curves.items()) if isinstance(curves, dict) else list(curves)
    if not items:
        raise field_error(ParameterError, "curves", curves, "at least one motion is needed")
    return items


def _style(i: int) -> dict:
    return {"marker": ".", "linestyle": "none", "markersize": 3, "alpha": 0.5} if i == 0 else {"linewidth": 1.5}


def _finish(fig, title: str | None, path) -> object:
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=110)
        log.info("wrote %s", path)
    return fig


def _columns(motion) -> tuple[str, ...]:
    cols = getattr(motion, "position_columns", None)
    return tuple(cols) if cols else AXIS_NAMES[: np.shape(motion.positions)[1]]


def path_3d(curves, title: str | None = None, path=None):
    """3-D path of the positions (figs 3.1, 3.3, 3.5, 3.7-3.9)."""
    fig = Figure(figsize=(5.5, 5))
    ax = fig.add_subplot(projection="3d")
    for i, (label, m) in enumerate(_items(curves)):
        p = np.asarray(m.positions, float)
        p = np.pad(p, ((0, 0), (0, 3 - p.shape[1]))) if p.shape[1] < 3 else p
        ax.plot(p[:, 0], p[:, 1], p[:, 2], label=label, **_style(i))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.legend(loc="best", fontsize="small")
    return _finish(fig, title, path)


def positions_over_time(curves, title: str | None = None, path=None):
    """Each position coordinate against time (figs 3.2, 3.4, 3.6)."""
    items = _items(curves)
    cols = _columns(items[0][1])
    fig = Figure(figsize=(6, 2.0 * len(cols) + 0.5))
    axes = fig.subplots(len(cols), 1, sharex=True, squeeze=False)[:, 0]
    for i, (label, m) in enumerate(items):
        for j, ax in enumerate(axes):
            ax.plot(m.t, np.asarray(m.positions)[:, j], label=label, **_style(i))
    for ax, name in zip(axes, cols):
        ax.set_ylabel(name)
    axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("t [s]")
    return _finish(fig, title, path)


def rotation_entries_over_time(curves, title: str | None = None, path=None):
    """The nine entries ``R_ij`` of the rotation matrix against time (figs 3.10-3.13, 3.15 a)."""
    items = _items(curves)
    fig = Figure(figsize=(9, 6.5))
    axes = fig.subplots(3, 3, sharex=True)
    for i, (label, m) in enumerate(items):
        r = np.asarray(m.orientations, float)
        for a in range(3):
            for b in range(3):
                axes[a, b].plot(m.t, r[:, a, b], label=label, **_style(i))
    for a in range(3):
        for b in range(3):
            axes[a, b].set_title(f"R{a + 1}{b + 1}", fontsize="small")
    for b in range(3):
        axes[2, b].set_xlabel("t [s]")
    axes[0, 0].legend(loc="best", fontsize="x-small")
    return _finish(fig, title, path)


def _euler(m) -> np.ndarray:
    e = getattr(m, "euler_zyx", None)
    if e is None:
        e = rotations.euler_zyx_path(np.asarray(m.orientations, float))
    return np.asarray(e, float)


def euler_over_time(curves, title: str | None = None, path=None, degrees: bool = False):
    """Euler ZYX angles ``(alpha, beta, gamma)`` (A.7-A.9, unwrapped) against time (figs 3.10-3.15 b)."""
    items = _items(curves)
    fig = Figure(figsize=(6, 6.5))
    axes = fig.subplots(3, 1, sharex=True)
    scale = 180.0 / np.pi if degrees else 1.0
    for i, (label, m) in enumerate(items):
        e = _euler(m) * scale
        for j in range(3):
            axes[j].plot(m.t, e[:, j], label=label, **_style(i))
    unit = "deg" if degrees else "rad"
    for ax, name in zip(axes, EULER_NAMES):
        ax.set_ylabel(f"{name} [{unit}]")
    axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("t [s]")
    return _finish(fig, title, path)


def thesis_figures(demo, trajectory, stem=None, title: str = "") -> dict[str, object]:
    """The figures of one 3.1.1 case: demonstration ("original") against the DMP rollout.

    Returns ``{kind: Figure}``; with ``stem`` each is saved as ``<stem>_<kind>.png``.
    """
    curves = {"original": demo, "DMP": trajectory}
    out = {}

    def where(kind):
        return None if stem is None else Path(f"{stem}_{kind}.png")

    if getattr(demo, "positions", None) is not None:
        out["path"] = path_3d(curves, title, where("path"))
        out["xyz"] = positions_over_time(curves, title, where("xyz"))
    if getattr(demo, "orientations", None) is not None:
        out["rotation"] = rotation_entries_over_time(curves, title, where("rotation"))
        out["euler"] = euler_over_time(curves, title, where("euler"))
    return out
