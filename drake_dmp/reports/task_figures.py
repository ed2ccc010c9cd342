"""Figures of the thesis's kinds for a Baxter task (3.2, figures 3.21-3.39).

Every function takes *motions*, :class:`~drake_dmp.dmp.trajectory.PoseTrajectory` objects with
positions ``x, y, z`` and orientations (a demonstration, a rollout, or a logged run's endpoint,
``TaskLog.endpoint``), and writes PNG files.

* :func:`plot_paths` - the translational and rotational information (figures 3.22, 3.25, 3.28):
  (a) 3-D path, (b) x/y/z versus time, (c) Euler angles versus time, (d) the nine rotation-matrix
  entries versus time, demonstration against DMP;
* :func:`plot_monitor` - the "real-time monitor" (figures 3.23, 3.26, 3.29): the *executed*
  coordinates, velocities and Euler angles of the demonstration run and of the DMP-driven run,
  from the simulation logs, side by side.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..dmp.rotations import nearest_branch

log = logging.getLogger(__name__)


def euler(motion, like=None) -> np.ndarray:
    """Euler ZYX angles (A.7-A.9), unwrapped in time, in degrees.

    With ``like`` (another motion) the whole series is shifted by the multiple of 2 pi per angle
    that brings its first sample nearest ``like``'s first sample: the same rotation can start on
    either branch (gamma = -180 deg vs +180 deg), and a figure comparing two motions must show
    them on one branch.
    """
    e = motion.euler_zyx
    if like is not None and len(e):
        ref = like.euler_zyx[0]
        e = e + (nearest_branch(e[0], ref) - e[0])
    return np.degrees(e)


def plot_paths(demo, dmp, path: Path, title: str = "") -> Path:
    """Figure 3.22-style: 3-D path, x/y/z(t), Euler(t) and R entries(t), demonstration vs DMP."""
    fig = Figure(figsize=(13, 9))
    ax = fig.add_subplot(2, 2, 1, projection="3d")
    for m, style, label in ((demo, "-", "demonstration"), (dmp, "--", "DMP")):
        p = np.asarray(m.positions)
        ax.plot(p[:, 0], p[:, 1], p[:, 2], style, label=label)
    ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", title="(a) 3-D path")
    ax.legend()
    ax = fig.add_subplot(2, 2, 2)
    for k, axis in enumerate("xyz"):
        line, = ax.plot(demo.t, np.asarray(demo.positions)[:, k], label=f"{axis} demo")
        ax.plot(dmp.t, np.asarray(dmp.positions)[:, k], "--", color=line.get_color(), label=f"{axis} DMP")
    ax.set(xlabel="t [s]", ylabel="position [m]", title="(b) displacements vs time")
    ax.legend(ncol=3, fontsize=8)
    ax = fig.add_subplot(2, 2, 3)
    e_demo, e_dmp = euler(demo), euler(dmp, like=demo)
    for k, name in enumerate(("alpha (z)", "beta (y)", "gamma (x)")):
        line, = ax.plot(demo.t, e_demo[:, k], label=f"{name} demo")
        ax.plot(dmp.t, e_dmp[:, k], "--", color=line.get_color(), label=f"{name} DMP")
    ax.set(xlabel="t [s]", ylabel="angle [deg]", title="(c) Euler angles ZYX vs time")
    ax.legend(ncol=3, fontsize=8)
    ax = fig.add_subplot(2, 2, 4)
    rd, rm = np.asarray(demo.orientations), np.asarray(dmp.orientations)
    for i in range(3):
        for j in range(3):
            line, = ax.plot(demo.t, rd[:, i, j], lw=1, label=f"r{i + 1}{j + 1}")
            ax.plot(dmp.t, rm[:, i, j], "--", lw=1, color=line.get_color())
    ax.set(xlabel="t [s]", ylabel="entry", title="(d) rotation matrix entries (solid demo, dashed DMP)")
    ax.legend(ncol=5, fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def plot_monitor(demo_run, dmp_run, path: Path, title: str = "") -> Path:
    """Figure 3.23-style real-time monitor: executed coordinates, velocities, Euler angles.

    Left column the demonstration's execution, right column the DMP-driven execution; the
    velocities are scaled by their peak speed as the thesis's monitor does ("scaled velocities").
    """
    fig = Figure(figsize=(12, 9))
    axes = fig.subplots(3, 2, sharex="col")
    for col, (m, who) in enumerate(((demo_run, "demonstration (joystick)"), (dmp_run, "DMP"))):
        # the DMP run's Euler angles on the demonstration run's branch, like the paths figure
        p, v, e = m.positions, m.velocities, euler(m, like=demo_run if col else None)
        vmax = max(float(np.linalg.norm(v, axis=1).max()), 1e-9)
        for k, axis in enumerate("xyz"):
            axes[0, col].plot(m.t, p[:, k], label=axis)
            axes[1, col].plot(m.t, v[:, k] / vmax, label=f"v{axis}")
        for k, name in enumerate(("alpha", "beta", "gamma")):
            axes[2, col].plot(m.t, e[:, k], label=name)
        axes[0, col].set(title=f"({'ab'[col]}) 3-D coordinates, {who}", ylabel="[m]")
        axes[1, col].set(title=f"({'cd'[col]}) scaled velocities, {who}", ylabel="v / |v|max")
        axes[2, col].set(title=f"({'ef'[col]}) Euler angles ZYX, {who}", ylabel="[deg]", xlabel="t [s]")
        for a in axes[:, col]:
            a.legend(fontsize=8)
            a.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def _save(fig, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    log.info("wrote %s", path)
    return path
