"""drake-dmp: imitation learning with Dynamic Movement Primitives, as Drake systems.

The public names are imported lazily, so ``import drake_dmp`` stays cheap and does not load
pydrake until a Drake system is asked for::

    import drake_dmp
    demo = drake_dmp.Demonstration(t, positions)          # or drake_dmp.load_demonstration(path)
    model = drake_dmp.fit(demo, n_basis=100)
    traj = model.rollout(goal=[1.0, 1.0, 1.0], duration=2.0)
    traj = model.rollout(obstacles=[drake_dmp.Sphere((0.5, 0.5, 0.5), 0.1)])  # avoid a sphere
    model.save("model.json"); model = drake_dmp.load("model.json")
    diagram = drake_dmp.build_dmp_diagram(model)          # a pydrake Diagram
    station = drake_dmp.build_station(drake_dmp.load_scenario("default"))  # Baxter, table, cubes
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

_EXPORTS = {
    "Demonstration": "drake_dmp.demonstrations.types",
    "load_demonstration": "drake_dmp.demonstrations.io",
    "save_demonstration": "drake_dmp.demonstrations.io",
    "fit": "drake_dmp.dmp.learn",
    "load": "drake_dmp.dmp.model",
    "DmpModel": "drake_dmp.dmp.model",
    "PoseTrajectory": "drake_dmp.dmp.trajectory",
    "Trajectory": "drake_dmp.dmp.rollout",
    "Sphere": "drake_dmp.dmp.coupling",
    "signed_distance_coupling": "drake_dmp.dmp.coupling",
    "build_dmp_diagram": "drake_dmp.systems.builder",
    "simulate_dmp": "drake_dmp.systems.simulate",
    "add_station": "drake_dmp.station.builder",
    "build_station": "drake_dmp.station.builder",
    "load_scenario": "drake_dmp.station.scenario",
}

__all__ = [  # the names of _EXPORTS
    "Demonstration",
    "DmpModel",
    "PoseTrajectory",
    "Sphere",
    "Trajectory",
    "add_station",
    "build_dmp_diagram",
    "build_station",
    "fit",
    "load",
    "load_demonstration",
    "load_scenario",
    "save_demonstration",
    "signed_distance_coupling",
    "simulate_dmp",
]


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'drake_dmp' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
