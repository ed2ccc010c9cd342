"""The Baxter station: scenario files, scene (table, cubes, target area, obstacles), controllers, builder.

    from drake_dmp.station import add_station, build_station, load_scenario
    station = add_station(builder, load_scenario("default"))      # into your DiagramBuilder
    diagram = build_station("default")                             # or a Diagram with named ports

Shared with the task layer: ``geometry.footprint_xy``/``tilt_deg`` (numpy only),
``contacts.contact_forces``/``contact_pairs`` (labels ``cube_<name>``, ``world``, link names),
``logs.add_station_logger`` (poses, arm angles, contact pairs), ``monitor.IK_STATUS_FIELDS``.

Names are imported lazily: ``import drake_dmp.station`` loads no pydrake.
"""

import importlib

_EXPORTS = {
    "Scenario": "scenario", "load_scenario": "scenario", "as_scenario": "scenario", "scenario_from_yaml": "scenario",
    "validate_scenario": "validation",
    "Station": "builder", "add_station": "builder", "build_station": "builder",
    "build_station_with_handle": "builder",
    "StationHarness": "harness", "R_WE_DOWN": "harness", "apply_overrides": "scenario",
    "placement_overrides": "scenario", "obstacle_overrides": "scenario", "ObstacleConfig": "scenario",
    "ObstacleCoupling": "obstacles", "ClearanceMonitor": "obstacles",
    "solve_arm_ik": "ik",
    "add_station_logger": "logs", "StationLog": "logs",
    "geometry": None, "contacts": None, "reach": None, "workspace": None, "monitor": None,
    "IK_STATUS_FIELDS": "monitor", "footprint_xy": "geometry", "tilt_deg": "geometry",
    "contact_forces": "contacts", "contact_pairs": "contacts",
}

__all__ = [  # noqa: RUF022 - grouped by module
    "Scenario", "load_scenario", "as_scenario", "scenario_from_yaml", "validate_scenario",
    "Station", "add_station", "build_station", "build_station_with_handle",
    "apply_overrides", "placement_overrides", "obstacle_overrides", "ObstacleConfig",
    "ObstacleCoupling", "ClearanceMonitor",
    "StationHarness", "R_WE_DOWN", "solve_arm_ik", "add_station_logger", "StationLog",
    "geometry", "contacts", "reach", "workspace", "monitor", "IK_STATUS_FIELDS", "footprint_xy", "tilt_deg",
    "contact_forces", "contact_pairs",
]


def __getattr__(name):
    if name in _EXPORTS:
        module = importlib.import_module(f"{__name__}.{_EXPORTS[name] or name}")
        value = module if _EXPORTS[name] is None else getattr(module, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
