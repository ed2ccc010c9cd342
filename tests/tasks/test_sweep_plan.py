"""What a validation sweep runs: every corner of reach, no empty sweeps, no dropped --cube-xy, push-two
placements whose straight pushes do not meet the other cube."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from drake_dmp.cli import main
from drake_dmp.errors import ParameterError
from drake_dmp.station.scenario import load_scenario
from drake_dmp.tasks.execution import check_cubes_xy
from drake_dmp.tasks.perturbations import corners, draw
from drake_dmp.tasks.scene import scene_geometry, task_scene
from drake_dmp.tasks.validate import plan


@pytest.mark.parametrize("seeds", [1, 3, 7])
def test_corners_set_runs_all_four_corners_whatever_seeds(seeds):
    geometry = scene_geometry(load_scenario("default"))
    cases = [c for c in plan(["reach"], ["corners"], seeds)]
    drawn = {draw(s, t, seed, geometry).cubes_xy[0] for t, s, seed in cases}
    assert len(cases) == 4 and drawn == set(corners(geometry, -1.0))
    # the random sets still follow --seeds
    assert len(plan(["reach"], ["start"], seeds)) == seeds


def test_empty_sweep_is_a_parameter_error_naming_the_combination():
    with pytest.raises(ParameterError, match=r"--tasks=push-one --sets=corners.*push-one takes nominal"):
        plan(["push-one"], ["corners"], 1)
    # a task the sets do not apply to is dropped from a non-empty sweep
    assert {t for t, _, _ in plan(["reach", "push-one"], ["corners"], 1)} == {"reach"}


def test_validate_cli_empty_sweep_exits_2(tmp_path, capsys):
    code = main(["validate", "--tasks", "push-one", "--sets", "corners", "--seeds", "1", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and "empty sweep" in err and "push-one" in err
    assert not (tmp_path / "results.csv").exists()


def test_extra_cube_xy_is_a_parameter_error():
    geometry = scene_geometry(load_scenario("default"))
    check_cubes_xy("push-one", geometry, [(0.6, -0.2)])
    with pytest.raises(ParameterError, match=r"--cube-xy=.*push-one moves 1 cube\(s\), got 2"):
        check_cubes_xy("push-one", geometry, [(0.6, -0.2), (0.6, -0.1)])


def test_simulate_cli_extra_cube_xy_exits_2_before_simulating(capsys):
    code = main(["simulate", "reach", "--cube-xy", "0.6,-0.2", "--cube-xy", "0.6,-0.1", "--json"])
    captured = capsys.readouterr()
    assert code == 2 and "--cube-xy" in captured.err and captured.out == ""


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000))
@example(seed=0)  # a seed whose first draw puts one cube on the other's way
def test_push_two_placements_keep_each_cubes_straight_ways_clear_of_the_other(seed):
    geometry = scene_geometry(task_scene("push-two", load_scenario("default")))
    pert = draw("placement", "push-two", seed, geometry)
    a, b = (np.asarray(c) for c in pert.cubes_xy)
    goal = np.asarray(pert.target_xy)
    gap = np.hypot(*geometry.cube_size[:2])  # two cubes' half diagonals: their footprints cannot meet
    for c, other in ((a, b), (b, a)):
        for corner in ((goal[0], c[1]), (c[0], goal[1])):  # along x then y, or y then x
            for p, q in ((c, np.asarray(corner)), (np.asarray(corner), goal)):
                s = np.clip((other - p) @ (q - p) / max(float((q - p) @ (q - p)), 1e-12), 0.0, 1.0)
                assert np.linalg.norm(other - (p + s * (q - p))) >= gap
