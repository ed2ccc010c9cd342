"""The ``obstacle`` perturbation set: where its box stands, and a reach around it end to end.

Budget: one reach and one push-one demonstration, six 11.75 s and one 43 s contact simulations
(about 2 minutes on 2 cores).
"""

import dataclasses
import json

import numpy as np
import pytest

from drake_dmp.cli import main
from drake_dmp.errors import ParameterError
from drake_dmp.station.scenario import apply_overrides, box_obstacles, obstacle_overrides
from drake_dmp.tasks import perturbations
from drake_dmp.tasks.demonstrator import record
from drake_dmp.tasks.execution import Outcome, avoidance_schedule, execute, learn
from drake_dmp.tasks.geometry import Rect, SceneGeometry
from drake_dmp.tasks.scene import scene_geometry, task_scene
from drake_dmp.tasks.specs import Tool
from drake_dmp.tasks.validate import plan


@pytest.fixture(scope="module")
def reach(scenario):
    rec = record("reach", scenario, seed=0)
    return rec, learn(rec.demo, "reach")


def _path(rec):
    return perturbations.travel_path(rec.demo, rec.segments)


def test_the_box_stands_on_the_demonstrated_path(reach, scenario):
    rec, _ = reach
    geometry = scene_geometry(scenario)
    path = _path(rec)
    for seed in range(6):
        pert = perturbations.draw("obstacle", "reach", seed, geometry, path=path)
        assert pert == perturbations.draw("obstacle", "reach", seed, geometry, path=path)  # seeded
        ((x, y, sx, sy, sz),) = pert.obstacles
        assert 0.05 <= sx <= 0.08 and 0.05 <= sy <= 0.08 and 0.10 <= sz <= 0.20
        inside = (np.abs(path[:, 0] - x) <= sx / 2) & (np.abs(path[:, 1] - y) <= sy / 2)
        assert np.any(inside & (path[:, 2] < geometry.table_top_z + sz))  # the path passes through it
        for k in range(len(geometry.cubes_xy)):
            assert np.linalg.norm(np.array([x, y]) - geometry.cube_p(k)[:2]) > 0.08
        # and the scenario flow accepts it (on the table, clear of cubes and target)
        apply_overrides(scenario, obstacle_overrides(scenario, box_obstacles(pert.obstacles)))


def test_the_set_applies_to_reach_push_one_pick_place(reach, scenario):
    triples = plan(["reach", "push-one", "push-two", "pick-place"], ["obstacle"], 2)
    assert {t for t, _, _ in triples} == {"reach", "push-one", "pick-place"}
    with pytest.raises(ParameterError, match="path"):
        perturbations.draw("obstacle", "reach", 0, scene_geometry(scenario))


def test_push_two_keeps_the_other_cube_as_an_obstacle_per_segment(scenario):
    geometry = scene_geometry(task_scene("push-two", scenario))
    segments = [type("S", (), {"t_end": float(t)})() for t in range(1, 21)]
    schedule = avoidance_schedule("push-two", geometry, segments, Tool())
    assert [moved for _, moved in schedule] == [("blue",), ("red",)]
    assert schedule[0][0] == 10.0 and schedule[1][0] == np.inf
    assert avoidance_schedule("reach", geometry, segments, Tool()) == [(np.inf, ("blue",))]


def test_reach_around_the_box_with_coupling_and_into_it_without(reach, scenario):
    rec, model = reach
    pert = perturbations.draw("obstacle", "reach", 0, scene_geometry(scenario), path=_path(rec))
    plain = execute("reach", scenario, model, rec.demo, pert, avoid=False)
    assert not plain.success and plain.reason.startswith("obstacle contact")
    assert any("obstacle_box_0" in pair for pair in plain.obstacle_contacts)
    assert plain.min_clearance <= 0.0
    avoided = execute("reach", scenario, model, rec.demo, pert)
    assert avoided.success, avoided.reason
    assert avoided.obstacle_contacts == [] and avoided.min_clearance > 0.002
    row = avoided.as_json()
    assert row["obstacle_contacts"] == [] and row["min_clearance"] == avoided.min_clearance


#: A box standing on the way of the corners set's second corner's plan made without it.
CORNER_BOX = (0.655, -0.178, 0.075, 0.074, 0.187)


def test_a_moved_cubes_segment_dmps_travel_over_a_box_and_the_coupling_keeps_them_farther(reach, scenario):
    rec, model = reach
    geometry = scene_geometry(scenario)
    corner = perturbations.draw("corners", "reach", 1, geometry)
    x, y, sx, sy, sz = CORNER_BOX
    planned = []
    execute("reach", scenario, model, rec.demo, corner, segments=rec.segments, avoid=False, on_plan=planned.append)
    pert = dataclasses.replace(corner, obstacles=(CORNER_BOX,))
    plain = execute("reach", scenario, model, rec.demo, pert, segments=rec.segments, avoid=False,
                    on_plan=planned.append)
    avoided = execute("reach", scenario, model, rec.demo, pert, segments=rec.segments, on_plan=planned.append)
    for path, crosses in zip(planned, (True, False, False)):
        path = np.asarray(path)
        over = (np.abs(path[:, 0] - x) <= sx / 2) & (np.abs(path[:, 1] - y) <= sy / 2)
        assert over.any()  # each plan passes the box's footprint ...
        assert np.any(path[over, 2] < geometry.table_top_z + sz) == crosses  # ... through it without the box
    assert plain.success and avoided.success, (plain.reason, avoided.reason)
    assert not any("open loop" in w for w in avoided.warnings)
    assert avoided.obstacle_contacts == [] and avoided.min_clearance > plain.min_clearance + 0.005


def test_push_one_replans_its_legs_round_a_box_by_its_second_descent(scenario):
    """The set's box stands by the spot where the demonstrated order comes down for the second
    push, closer than the wrist's radius: the re-planned segments push the other leg first and
    travel over the box."""
    rec = record("push-one", scenario, seed=0)
    model = learn(rec.demo, "push-one")
    pert = perturbations.draw("obstacle", "push-one", 2, scene_geometry(scenario), path=_path(rec))
    out = execute("push-one", scenario, model, rec.demo, pert, segments=rec.segments)
    assert out.success, out.reason
    assert out.obstacle_contacts == [] and out.min_clearance > 0.02
    assert max(c.error_xy for c in out.cubes) < 0.005


def test_without_obstacles_min_clearance_is_null():
    row = Outcome("reach", True, "").as_json()
    assert row["min_clearance"] is None and row["obstacle_contacts"] == []


def test_simulate_obstacle_json(reach, scenario, capsys):
    rec, _ = reach
    pert = perturbations.draw("obstacle", "reach", 0, scene_geometry(scenario), path=_path(rec))
    box = ",".join(repr(v) for v in pert.obstacles[0])  # the very box of the in-process run
    code = main(["simulate", "reach", "--obstacle", box, "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["success"] is True, out["reason"]
    assert out["obstacle_contacts"] == [] and out["min_clearance"] > 0.0


@pytest.mark.parametrize("box, field", [
    ("0.2,0.0,0.06,0.06,0.15", "obstacles[0].xy"),       # off the table
    ("0.65,-0.1,0.06,0.06,0.15", "obstacles[0].xy"),     # on the blue cube
    ("0.5,-0.3,0.06,-0.06,0.15", "obstacles[0].size"),   # negative size
])
def test_simulate_refuses_a_bad_box_before_recording(box, field, capsys, monkeypatch):
    from drake_dmp.tasks import demonstrator

    monkeypatch.setattr(demonstrator, "record", lambda *a, **k: pytest.fail("recorded before checking --obstacle"))
    assert main(["simulate", "reach", "--obstacle", box]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0], err


def test_a_perturbation_the_scene_cannot_draw_is_an_infeasible_case(scenario):
    """No box fits the path: the case is an infeasible row, not an aborted sweep."""
    pert = perturbations.Perturbation("obstacle", 0, notes={"infeasible": "obstacle='push-one': no room"})
    out = execute("push-one", scenario, None, None, pert)
    assert out.feasible is False and not out.success and "no room" in out.reason


@pytest.mark.parametrize("seed", range(10))
def test_a_box_size_that_fits_nowhere_is_drawn_again_from_the_range(seed):
    """One low point of the path, 10 cm from its start: only boxes up to ~7 cm square fit there."""
    geometry = SceneGeometry(table_top_z=0.78, table=Rect((0.7, 0.0), (0.3, 0.6)), cube_size=(0.045, 0.028, 0.045),
                             cubes_xy=((0.65, 0.25),), target=Rect((0.8, 0.40), (0.075, 0.075)))
    d = 0.5 * np.hypot(0.07, 0.07) + perturbations.OBSTACLE_MARGIN
    path = [(0.55, -0.3, 0.85), (0.55 + d, -0.3, 0.85)]
    x, y, sx, sy, sz = perturbations.draw("obstacle", "reach", seed, geometry, path=path).obstacles[0]
    assert (x, y) == pytest.approx(path[1][:2])
    assert 0.5 * np.hypot(sx, sy) + perturbations.OBSTACLE_MARGIN <= d
    assert all(lo <= v <= hi for v, (lo, hi) in ((sx, perturbations.OBSTACLE_WIDTH), (sy, perturbations.OBSTACLE_WIDTH),
                                                 (sz, perturbations.OBSTACLE_HEIGHT)))
