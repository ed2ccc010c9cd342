"""The Baxter station: scenario files, scene (table, cubes, target area), controllers, builder.

    from drake_dmp.station import add_station, build_station, load_scenario
    station = add_station(builder, load_scenario("default"))      # into your DiagramBuilder
    diagram = build_station("default")                             # or a Diagram with named ports
"""

from .builder import Station, add_station, build_station, build_station_with_handle
from .scenario import Scenario, load_scenario, scenario_from_yaml

__all__ = ["Scenario", "Station", "add_station", "build_station", "build_station_with_handle", "load_scenario",
           "scenario_from_yaml"]
