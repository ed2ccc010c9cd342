"""Obstacles in the scenario and the station: validation naming the field, welded geometry with
contact labels, the pair distance queries the coupling and the clearance monitor use."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from drake_dmp.errors import ScenarioError
from drake_dmp.station.builder import add_station, build_station_with_handle, make_simulator
from drake_dmp.station.obstacles import (
    ClearanceMonitor,
    ObstacleCoupling,
    add_clearance_monitor,
    body_geometries,
    closest,
    tool_bodies,
)
from drake_dmp.station.scenario import ObstacleConfig, box_obstacles, load_scenario, obstacle_overrides

BOX = "{name: b, shape: box, size: [0.06, 0.06, 0.15], xy: [0.50, -0.15]}"


@pytest.mark.parametrize("text, field, words", [
    ("obstacles: [{name: b, size: [0.06, -0.06, 0.15], xy: [0.55, -0.2]}]", "obstacles[0].size", "positive"),
    ("obstacles: [{name: b, size: [0.06, 0.0, 0.15], xy: [0.55, -0.2]}]", "obstacles[0].size", "positive"),
    ("obstacles: [{name: b, xy: [0.65, 0.1]}]", "obstacles[0].xy", "overlaps cubes[0]"),
    ("obstacles: [{name: b, xy: [0.80, -0.31]}]", "obstacles[0].xy", "target area"),
    ("obstacles: [{name: b, xy: [0.2, -0.3]}]", "obstacles[0].xy", "not on the table"),
    ("obstacles: [{name: b, xy: [0.55, 0.59], yaw_deg: 45}]", "obstacles[0].xy", "not on the table"),
    ("obstacles: [{name: b, shape: cone}]", "obstacles[0].shape", "box"),
    ("obstacles: [{name: b, shape: cylinder, xy: [0.5, 0]}]", "obstacles[0].size", "(radius, height)"),
    (("obstacles: [{name: b, shape: cylinder, size: [0.03, 0.1], xy: [0.5, 0]}, "
      "{name: b, shape: cylinder, size: [0.03, 0.1], xy: [0.5, 0.3]}]"), "obstacles[1].name", "duplicate"),
    ("obstacles: [{name: 'a b', xy: [0.5, 0]}]", "obstacles[0].name", "identifier"),
    ("obstacles: [{name: b, colour: red}]", "obstacles[0].colour", "unknown key"),
    ("obstacles: [{name: b, size: [0.06, 0.06, 1.5], xy: [0.5, 0]}]", "obstacles[0].size", "<= 0.5"),
    ("obstacles: [{name: b, xy: [0.5, .nan]}]", "obstacles[0].xy[1]", "finite"),
    ("obstacles: {name: b}", "obstacles", "list"),
])
def test_bad_obstacles_name_the_field(text, field, words):
    with pytest.raises(ScenarioError) as info:
        load_scenario("default", overrides=text)
    message = str(info.value)
    assert message.startswith(f"{field}=") and words in message and "\n" not in message, message


def test_obstacles_load_and_the_override_adds_to_them():
    s = load_scenario("default", overrides=f"obstacles: [{BOX}]")
    assert s.obstacles == [ObstacleConfig("b", "box", [0.06, 0.06, 0.15], [0.50, -0.15], 0.0)]
    text = obstacle_overrides(s, box_obstacles([(0.5, 0.3, 0.05, 0.07, 0.12)]))
    both = load_scenario("default", overrides=text)
    assert [o.name for o in both.obstacles] == ["b", "box_0"]
    assert both.obstacles[1].size == [0.05, 0.07, 0.12] and both.obstacles[1].xy == [0.5, 0.3]


@pytest.fixture(scope="module")
def station():
    scenario = load_scenario("default", overrides=(
        f"obstacles: [{BOX}, {{name: c, shape: cylinder, size: [0.03, 0.10], xy: [0.50, 0.30]}}]"))
    diagram, st = build_station_with_handle(scenario)
    simulator = make_simulator(diagram, scenario)
    st.set_initial_conditions(simulator.get_mutable_context())
    simulator.AdvanceTo(0.1)
    return diagram, st, simulator


def test_obstacles_are_welded_standing_on_the_table(station):
    diagram, st, simulator = station
    query = diagram.GetOutputPort("query_object").Eval(simulator.get_context())
    table_z = st.scenario.table.height
    for name, height in (("b", 0.15), ("c", 0.10)):
        X = query.GetPoseInWorld(st.scene.obstacle_geometries[name])
        assert X.translation()[2] == pytest.approx(table_z + 0.5 * height)
        assert st.plant.GetBodyByName(f"obstacle_{name}").is_floating_base_body() is False
    assert st.plant.num_positions() == st.plant.num_positions(st.baxter.model_instance) + 7 * 2  # two cubes only


def test_pair_distances_and_gradients(station):
    diagram, st, simulator = station
    query = diagram.GetOutputPort("query_object").Eval(simulator.get_context())
    tools = body_geometries(st.plant, tool_bodies("right"), st.baxter.model_instance)
    assert len(tools) >= 5
    box = st.scene.obstacle_geometries["b"]
    d, n = closest(query, tools, [box])
    assert d.shape == (1,) and n.shape == (1, 3) and d[0] > 0.05
    assert np.linalg.norm(n[0]) == pytest.approx(1.0)
    # the gradient points from the box towards the tool (moving the tool along it increases d)
    p_tool = query.GetPoseInWorld(tools[0]).translation()
    p_box = query.GetPoseInWorld(box).translation()
    assert n[0] @ (p_tool - p_box) > 0


def test_coupling_and_clearance_systems_wire_and_run():
    """The coupling holds zero far from the obstacles; the monitor records one clearance per sample."""
    scenario = load_scenario("default", overrides=f"obstacles: [{BOX}]")
    builder = DiagramBuilder()
    st = add_station(builder, scenario)
    tools = body_geometries(st.plant, tool_bodies("right"), st.baxter.model_instance)
    groups = [(list(st.scene.obstacle_geometries.values()), {"influence": 0.1})]
    coupling = builder.AddSystem(ObstacleCoupling(tools, [(np.inf, groups)], 0.01))
    builder.Connect(st.output_port("query_object"), coupling.GetInputPort("query_object"))
    builder.ExportInput(coupling.GetInputPort("dmp.velocity"), "v")
    monitor = add_clearance_monitor(builder, st, 0.02)
    assert isinstance(monitor, ClearanceMonitor)
    diagram = builder.Build()
    simulator = make_simulator(diagram, scenario)
    context = simulator.get_mutable_context()
    st.set_initial_conditions(context)
    diagram.GetInputPort("v").FixValue(context, [0.0, 0.3, -0.2])
    simulator.AdvanceTo(0.1)
    acc = coupling.get_output_port().Eval(coupling.GetMyContextFromRoot(context))
    assert np.allclose(acc, 0.0)  # the tool starts > 0.1 m from the box, beyond the influence
    assert len(monitor.samples) == 6 and 0.0 < monitor.min_clearance < 1.0
    assert monitor.touching == set()
