"""drake-dmp through its two public paths: the Python API and the Drake Diagram.

* API: ``drake_dmp.fit(Demonstration(t, p[, R]), n_basis=n)`` then ``model.rollout(samples=500)``
  (its default method, the exact per-step solution of the linear transformation system for
  translation and the SO(3) integrator for orientation);
* Diagram: ``drake_dmp.systems.builder.build_dmp_diagram(model)`` then
  ``simulate_dmp(diagram, duration, samples, integrator=...)`` (a Drake ``Simulator``).

The fit time includes building the :class:`~drake_dmp.Demonstration` from the raw arrays (its
validation and derivatives), since the peers also start from raw arrays.
"""

from __future__ import annotations

import bench_common
import numpy as np
from bench_common import N_SAMPLES


def demonstration(t, positions, rotations=None):
    from drake_dmp.demonstrations.types import Demonstration

    return Demonstration(t, positions=positions, orientations=rotations)


def fit(t, positions, n_basis: int, rotations=None, orientation: str = "quaternion"):
    import drake_dmp

    demo = demonstration(t, positions, rotations)
    if rotations is None:
        return drake_dmp.fit(demo, n_basis=n_basis)
    return drake_dmp.fit(demo, n_basis=n_basis, rotation_basis=n_basis, orientation=orientation)


def rollout(model, n_samples: int = N_SAMPLES, method: str | None = None):
    traj = model.rollout(samples=n_samples, method=method) if method else model.rollout(samples=n_samples)
    return traj


def diagram_available() -> str | None:
    try:
        from drake_dmp.systems import builder, simulate  # noqa: F401
    except Exception as exc:  # noqa: BLE001 - report why the Diagram rows are missing
        return f"{type(exc).__name__}: {exc}"
    return None


def build_diagram(model, integrator: str | None = None, n_samples: int = N_SAMPLES):
    """The DMP Diagram; for the ``"thesis"`` integrator in discrete mode with ``dt = T / (samples - 1)``."""
    from drake_dmp.systems.builder import build_dmp_diagram

    if integrator == "thesis":
        return build_dmp_diagram(model, time_step=model.duration / (n_samples - 1))
    return build_dmp_diagram(model)


def simulate(model_or_diagram, n_samples: int = N_SAMPLES, duration: float | None = None,
             integrator: str | None = None, stats: dict | None = None):
    """``simulate_dmp`` in Drake's Simulator; ``stats`` receives its integrator counts."""
    from drake_dmp.systems.simulate import simulate_dmp

    kw = {"stats": stats} if stats is not None else {}
    if integrator is not None:
        kw["integrator"] = integrator
    duration = bench_common.DURATION if duration is None else duration
    return simulate_dmp(model_or_diagram, duration, n_samples, **kw)


def traj_positions(traj):
    return np.asarray(traj.t), np.asarray(traj.positions)


def traj_rotations(traj):
    return np.asarray(traj.orientations)
