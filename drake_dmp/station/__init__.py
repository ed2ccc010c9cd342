"""The Baxter station: scenario files, scene (table, cubes, target area), controllers, builder.

    from drake_dmp.station import add_station, build_station, load_scenario
    station = add_station(builder, load_scenario("default"))      # into your DiagramBuilder
    diagram = build_station("default")                             # or a Diagram with named ports

Names are imported lazily, so ``drake_dmp.station.scenario`` can be used without loading pydrake's
systems.
"""

import importlib

_EXPORTS = {
    "Scenario": "scenario", "load_scenario": "scenario", "scenario_from_yaml": "scenario",
    "validate_scenario": "scenario",
    "Station": "builder", "add_station": "builder", "build_station": "builder",
    "build_station_with_handle": "builder",
    "StationRun": "run", "R_WE_DOWN": "run",
    "solve_arm_ik": "ik",
    "add_station_logger": "logs", "StationLog": "logs",
    "checks": None,
}

__all__ = [  # noqa: RUF022 - grouped by module
    "Scenario", "load_scenario", "scenario_from_yaml", "validate_scenario",
    "Station", "add_station", "build_station", "build_station_with_handle",
    "StationRun", "R_WE_DOWN", "solve_arm_ik", "add_station_logger", "StationLog", "checks",
]


def __getattr__(name):
    if name in _EXPORTS:
        module = importlib.import_module(f"{__name__}.{_EXPORTS[name] or name}")
        value = module if _EXPORTS[name] is None else getattr(module, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
