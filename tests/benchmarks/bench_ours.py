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

import numpy as np
from bench_common import DURATION, N_SAMPLES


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
        from drake_dmp.systems import builder
    except Exception as exc:  # noqa: BLE001 - report why the Diagram rows are missing
        return f"{type(exc).__name__}: {exc}"
    if not hasattr(builder, "simulate_dmp"):
        return "drake_dmp.systems.builder has no simulate_dmp"
    return None


def build_diagram(model):
    from drake_dmp.systems.builder import build_dmp_diagram

    return build_dmp_diagram(model)


def simulate(diagram, n_samples: int = N_SAMPLES, duration: float = DURATION,
             integrator: str | None = None):
    from drake_dmp.systems.builder import simulate_dmp

    if integrator is None:
        return simulate_dmp(diagram, duration, n_samples)
    return simulate_dmp(diagram, duration, n_samples, integrator=integrator)


def traj_positions(traj):
    return np.asarray(traj.t), np.asarray(traj.positions)


def traj_rotations(traj):
    return np.asarray(traj.orientations)
