"""Scenario files: shipped ones load, bad input is a ScenarioError naming the field."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from drake_dmp.errors import ScenarioError
from drake_dmp.station.scenario import (
    THESIS_CUBE_SIZE,
    CubeConfig,
    Scenario,
    TableConfig,
    apply_overrides,
    load_scenario,
    placement_overrides,
    scenario_from_yaml,
)
from drake_dmp.station.validation import validate_scenario


@pytest.mark.parametrize("name", ["default", "one_cube"])
def test_shipped_scenarios_load(name):
    s = load_scenario(name)
    assert isinstance(s, Scenario) and s.cubes
    assert tuple(s.cubes[0].size) == THESIS_CUBE_SIZE
    assert s.baxter.base_height == 0.93


def test_default_scene_contents():
    s = load_scenario("default")
    assert [c.name for c in s.cubes] == ["red", "blue"]
    assert s.target_area is not None and s.plant.contact_model == "hydroelastic_with_fallback"


@pytest.mark.parametrize("text, field", [
    ("tabel: {height: 0.8}", "tabel"),
    ("cubes: [{name: a, colour: [1, 0, 0, 1]}]", "cubes[0].colour"),
    ("plant: {time_step: -0.001}", "plant.time_step"),
    ("plant: {time_step: fast}", "plant.time_step"),
    ("plant: {discrete_contact_approximation: tamsi}", "plant.discrete_contact_approximation"),
    ("cubes: [{name: a, size: [0.045, -0.028, 0.045]}]", "cubes[0].size"),
    ("cubes: [{name: a, mass: -0.05}]", "cubes[0].mass"),
    ("cubes: [{name: a, mass: 0}]", "cubes[0].mass"),
    ("table: {size: [0.6, -1.0]}", "table.size"),
    ("cubes: [{name: a, xy: [0.6, 0.0]}, {name: b, xy: [0.62, 0.01]}]", "cubes[1].xy"),
    ("cubes: [{name: a, xy: [0.6, 0.0]}, {name: a, xy: [0.6, 0.3]}]", "cubes[1].name"),
    ("cubes: [{name: a, xy: [0.99, 0.0]}]", "cubes[0].xy"),
    ("cubes: [{name: a, xy: [0.6, 0.59], yaw_deg: 45}]", "cubes[0].xy"),
    ("target_area: {xy: [1.2, 0.0]}", "target_area.xy"),
    ("target_area: {xy: [0.7, 0.0], size: [0.1, 2.0]}", "target_area.xy"),
    ("baxter: {initial_pose: relaxed}", "baxter.initial_pose"),
    ("baxter: {left_q: [0, 0, 0]}", "baxter.left_q"),
    ("baxter: {active_arms: [middle]}", "baxter.active_arms"),
    ("control: {velocity_limit_scale: 1.5}", "control.velocity_limit_scale"),
    ("baxter: {left_q: [0, 5, 0, 0, 0, 0, 0]}", "baxter.left_q[1]"),            # past left_s1's limit
    ("control: {right_posture: [0, 0, 0, -1, 0, 0, 0]}", "control.right_posture[3]"),
    ("baxter: {initial_gripper_width: 0.15}", "baxter.initial_gripper_width"),  # jaw opens to ~5.3 cm
    ("baxter: {base_height: 0.2}", "baxter.base_height"),
    ("table: {height: 0.1}", "table.height"),
    ("table: {height: 2.0}", "table.height"),
    ("cubes: [{name: a, color: [5, -1, 0, 1]}]", "cubes[0].color[0]"),
    ("cubes: {name: a}", "cubes"),
    ("cubes: [5]", "cubes[0]"),
    ("table: null", "table"),
    ("cubes: [{name: a, xy: [0.95, 0.0]}]", "cubes[0].xy"),                     # on the table, out of reach
    ("target_area: {xy: [0.92, 0.0], size: [0.1, 0.1]}", "target_area.xy"),
    ("plant: {contact_model: hydroelastic}", "plant.contact_model"),            # Drake's name now
    ("plant: {contact_model: spheres}", "plant.contact_model"),
    ("contact: {point_stiffness: -1.0}", "contact.point_stiffness"),
])
def test_bad_scenarios_name_the_field(text, field):
    with pytest.raises(ScenarioError) as info:
        scenario_from_yaml(text)
    assert str(info.value).startswith(f"{field}=") or f": {field}" in str(info.value), str(info.value)


@pytest.mark.parametrize("text, new", [
    ("plant: {hydroelastic_modulus: 1.0e6}", "contact.hydroelastic_modulus"),
    ("plant: {rigid_table: false}", "contact.rigid_table"),
    ("visualization: {enabled: true}", "visualization.enable_meshcat_creation"),
])
def test_renamed_keys_say_the_new_name(text, new):
    with pytest.raises(ScenarioError, match=f"renamed: now {new}$"):
        scenario_from_yaml(text)


def test_overrides_apply_on_top_of_the_file():
    s = load_scenario("one_cube", overrides="baxter: {active_arms: [left, right]}\nplant: {time_step: 0.005}")
    assert s.baxter.active_arms == ["left", "right"] and s.plant.time_step == 0.005
    assert s.plant.discrete_contact_approximation == "lagged" and [c.name for c in s.cubes] == ["red"]
    with pytest.raises(ScenarioError, match=r"^overrides: plant\.time_step=-1\.0|^plant\.time_step="):
        load_scenario("one_cube", overrides="plant: {time_step: -1.0}")


def test_placement_override_moves_cubes_and_target():
    base = load_scenario("default")
    s = apply_overrides(base, placement_overrides(base, cubes_xy=[(0.6, 0.05)], target_xy=(0.7, -0.2)))
    assert s.cubes[0].xy == [0.6, 0.05] and s.cubes[0].color == base.cubes[0].color
    assert s.cubes[1].xy == base.cubes[1].xy and s.target_area.xy == [0.7, -0.2]
    assert base.cubes[0].xy == [0.65, 0.10]                      # the loaded scenario is untouched
    off = placement_overrides(base, target_xy=(0.75, 0.9))       # off the table: only the judge needs it
    with pytest.raises(ScenarioError, match=r"^target_area\.xy="):
        apply_overrides(base, off)
    assert apply_overrides(base, off, check_target=False).target_area.xy == [0.75, 0.9]


def test_unknown_file_is_a_scenario_error(tmp_path):
    with pytest.raises(ScenarioError, match="scenario="):
        load_scenario(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("cubes: [{name: a,\n")
    with pytest.raises(ScenarioError, match="not valid YAML"):
        load_scenario(bad)


@given(x=st.floats(0.45, 0.6), y=st.floats(-0.3, 0.3), yaw0=st.floats(-180, 180), yaw1=st.floats(-180, 180),
       dist=st.floats(0.0, 0.1), angle=st.floats(-3.14, 3.14))
def test_cube_overlap_agrees_with_distance(x, y, yaw0, yaw1, dist, angle):
    """Footprints overlap below the inscribed distance and never beyond the circumscribed one."""
    import math

    w = THESIS_CUBE_SIZE
    x1, y1 = x + dist * math.cos(angle), y + dist * math.sin(angle)
    s = Scenario(table=TableConfig(size=[2.0, 2.0], xy=[1.3, 0.0]),
                 cubes=[CubeConfig(name="a", xy=[x, y], yaw_deg=yaw0), CubeConfig(name="b", xy=[x1, y1], yaw_deg=yaw1)])
    inscribed, circumscribed = min(w[0], w[1]), math.hypot(w[0], w[1])
    if dist < inscribed * 0.999:
        with pytest.raises(ScenarioError, match="overlaps"):
            validate_scenario(s)
    elif dist > circumscribed * 1.001:
        assert len(validate_scenario(s).cubes) == 2


def test_scientific_notation_is_a_number():
    """YAML 1.1 reads ``5.0e6`` as a string untyped; the scenario loader must still take it."""
    s = scenario_from_yaml("contact: {hydroelastic_modulus: 5.0e6}\nplant: {time_step: 1e-2}\n"
                           "cubes: [{name: a, size: [4.5e-2, 2.8e-2, 4.5e-2]}]")
    assert s.contact.hydroelastic_modulus == 5.0e6 and s.plant.time_step == 0.01
    assert s.cubes[0].size == [0.045, 0.028, 0.045]


def test_python_built_scenario_errors_name_the_field():
    with pytest.raises(ScenarioError, match=r"^cubes\[0\]\.size\[1\]='x'"):
        validate_scenario(Scenario(cubes=[CubeConfig(name="a", size=[0.045, "x", 0.045])]))
    with pytest.raises(ScenarioError, match=r"^table="):
        validate_scenario(Scenario(table=None))


def test_reach_check_follows_the_active_arms():
    """A cube far on the right is reachable by the right arm only."""
    text = "cubes: [{name: a, xy: [0.55, -0.55]}]\ntarget_area: null\nbaxter: {active_arms: %s}"
    assert scenario_from_yaml(text % "[right]").cubes[0].xy == [0.55, -0.55]
    with pytest.raises(ScenarioError, match="cubes\\[0\\].xy=.*left arm falls"):
        scenario_from_yaml(text % "[left]")


def test_joint_limits_of_the_check_are_the_plants():
    from drake_dmp.station import facts
    from drake_dmp.station.controllers import make_controller_plant

    _, baxter = make_controller_plant(Scenario())
    for side in ("left", "right"):
        lower, upper = baxter.position_limits(side)
        assert (facts.arm_position_limits(side)[0] == lower).all() and (facts.arm_position_limits(side)[1] == upper).all()
