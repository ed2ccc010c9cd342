"""Shared pieces of the benchmark harness: demonstrations, timing, error metrics.

Like with like
--------------
Every library learns from the *same* samples (the thesis's nonlinear function, 3.1.1, sampled 500
times on ``t in [0, 1]`` s by :func:`drake_dmp.demonstrations.thesis.thesis_demo`) with the same
gains (``alpha_y_dot = 25, alpha_y = 4``, thesis 2.3 / chapter 3) and the same basis count, and is
asked for 500 output samples.  Each library's output sample is compared with the *analytic*
demonstration function evaluated at the time that library says the sample belongs to (so a
library whose grid is shifted, like pydmps', is not penalised for the shift, and none is compared
against an interpolation).  Errors:

* translation: RMS over samples of the Euclidean distance ``|p_k - p_demo(t_k)|`` and the end
  error ``|p_last - p_demo(T)|`` (the goal);
* rotation: RMS over samples of the angle of ``R_demo(t_k)^T R_k`` (rad) and its end value.
"""

from __future__ import annotations

import gc
import logging
import statistics
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

log = logging.getLogger("drake_dmp.bench")

N_SAMPLES = 500
DURATION = 1.0  # s; the span of thesis_demo; run.py --durations sets it per pass of the translation and pose
# sections (scaling and memory always use the 1-s demo)
GAINS = {"alpha_y_dot": 25.0, "alpha_y": 4.0}  # thesis chapter 3 (Schaal 2003; Ude 2014)


def thesis_positions(t) -> np.ndarray:
    """The analytic nonlinear function of 3.1.1 at times ``t``: ``(T, 3)``."""
    from drake_dmp.demonstrations.thesis import thesis_function

    return thesis_function("nonlinear", t)


def thesis_rotations(t) -> np.ndarray:
    """The analytic Euler-nonlinear orientation of 3.1.1 at times ``t``: ``(T, 3, 3)`` (A.5)."""
    from drake_dmp.demonstrations.thesis import thesis_function
    
    return Rotation.from_euler("ZYX", thesis_function("euler_nonlinear", t)).as_matrix()


@dataclass(frozen=True)
class DemoArrays:
    """Raw arrays of a demonstration, as every library receives them."""

    t: np.ndarray
    positions: np.ndarray
    rotations: np.ndarray | None = None
    quaternions: np.ndarray | None = None  # (w, x, y, z), continuous signs


def _duration(duration: float | None) -> float:
    return DURATION if duration is None else float(duration)


def translation_demo(n_samples: int = N_SAMPLES, duration: float | None = None) -> DemoArrays:
    t = np.linspace(0.0, _duration(duration), n_samples)
    return DemoArrays(t, thesis_positions(t))


def pose_demo(n_samples: int = N_SAMPLES, duration: float | None = None) -> DemoArrays:
    """Positions of the nonlinear function with the Euler-nonlinear orientation, as quaternions too."""
    from drake_dmp.dmp.rotations import quaternion_path

    t = np.linspace(0.0, _duration(duration), n_samples)
    r = thesis_rotations(t)
    return DemoArrays(t, thesis_positions(t), r, quaternion_path(r))


@dataclass
class Timing:
    """Wall times of repeated calls (seconds); ``median`` is what the tables quote."""

    times: list[float] = field(default_factory=list)

    @property
    def median(self) -> float:
        return statistics.median(self.times) if self.times else float("nan")

    @property
    def spread(self) -> float:
        """Inter-quartile range relative to the median (a noise indicator)."""
        if len(self.times) < 4:
            return float("nan")
        q = statistics.quantiles(self.times, n=4)
        return (q[2] - q[0]) / self.median


def time_calls(fn, repeats: int, warmup: int = 1):
    """Call ``fn()`` ``warmup + repeats`` times; return (Timing of the repeats, last result).

    The garbage collector is disabled around each call (and run between calls) so that a
    collection triggered by an earlier measurement does not land inside a later one.
    """
    result = None
    for _ in range(warmup):
        result = fn()
    timing = Timing()
    for _ in range(repeats):
        gc.collect()
        gc.disable()
        try:
            t0 = time.perf_counter()
            result = fn()
            timing.times.append(time.perf_counter() - t0)
        finally:
            gc.enable()
    return timing, result


def translation_errors(t_out, p_out, duration: float | None = None) -> dict:
    """RMS and end error of positions ``p_out`` sampled at times ``t_out`` against the demo."""
    t_out = np.asarray(t_out, dtype=float)
    p_out = np.asarray(p_out, dtype=float)
    dist = np.linalg.norm(p_out - thesis_positions(t_out), axis=1)
    end = np.linalg.norm(p_out[-1] - thesis_positions(np.array([_duration(duration)]))[0])
    return {"rms": float(np.sqrt(np.mean(dist**2))), "end": float(end),
            "samples": len(t_out), "t_first": float(t_out[0]), "t_last": float(t_out[-1])}


def rotation_angles(r_ref, r) -> np.ndarray:
    """Angle (rad) of ``R_ref^T R`` per sample, robust near 0 (via the chordal distance)."""
    d = np.linalg.norm(np.asarray(r) - np.asarray(r_ref), axis=(-2, -1))
    return 2.0 * np.arcsin(np.clip(d / (2.0 * np.sqrt(2.0)), 0.0, 1.0))


def rotation_errors(t_out, r_out, duration: float | None = None) -> dict:
    t_out = np.asarray(t_out, dtype=float)
    ang = rotation_angles(thesis_rotations(t_out), r_out)
    end = rotation_angles(thesis_rotations(np.array([_duration(duration)])), np.asarray(r_out)[-1:])[0]
    return {"rot_rms": float(np.sqrt(np.mean(ang**2))), "rot_end": float(end)}


def quats_to_matrices(q) -> np.ndarray:
    from drake_dmp.dmp.rotations import quat_to_matrix

    return quat_to_matrix(np.asarray(q, dtype=float))


def machine_info() -> dict:
    import os
    import platform

    info = {"python": platform.python_version(), "machine": platform.machine(),
            "cpus": os.cpu_count(), "numpy": np.__version__}
    try:
        info["load_avg_1min"] = os.getloadavg()[0]
    except OSError:
        pass
    from importlib import metadata

    for dist in ("drake", "drake-dmp", "pydmps", "movement-primitives", "pytransform3d", "scipy"):
        try:
            info[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            info[dist] = None
    return info
