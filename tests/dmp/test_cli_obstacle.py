"""``drake-dmp rollout --obstacle X,Y,Z,R``: spheres avoided, bad values refused in one line (exit 2)."""

import numpy as np
import pytest

from drake_dmp.cli import main
from drake_dmp.demonstrations import Demonstration, thesis_demo
from drake_dmp.demonstrations.io import save_demonstration


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    folder = tmp_path_factory.mktemp("obstacle_models")
    demo = thesis_demo("linear")
    save_demonstration(demo, folder / "line.csv")
    save_demonstration(Demonstration(demo.t, demo.positions[:, :2], position_columns=("x", "y")), folder / "flat.csv")
    for name in ("line", "flat"):
        assert main(["fit", str(folder / f"{name}.csv"), "-o", str(folder / f"{name}.json"), "--basis", "30"]) == 0
    return folder


def test_obstacles_are_avoided_and_negative_coordinates_parse(models, tmp_path):
    """Two spheres on the demonstrated line (the second at negative coordinates of a shifted
    start): the written path stays outside both."""
    out = tmp_path / "out.csv"
    spheres = [(0.65, 0.62, 0.66, 0.08), (-0.35, -0.38, -0.34, 0.05)]
    argv = ["rollout", str(models / "line.json"), "-o", str(out), "--start", "-1,-1,-1"]
    for sphere in spheres:
        argv += ["--obstacle", ",".join(map(str, sphere))]
    assert main(argv) == 0
    positions = np.loadtxt(out, delimiter=",", skiprows=1, usecols=(1, 2, 3))
    for *center, radius in spheres:
        assert (np.linalg.norm(positions - center, axis=1) - radius).min() > 0
    assert main([*argv[:4], "--start", "-1,-1,-1", "--obstacle", "-0.35,-0.38,-0.34,0.05", "--coupling", "park"]) == 0


@pytest.mark.parametrize("value, fragment", [
    ("0,0,0", "expected 4"), ("0,0,0,0.1,2", "expected 4"), ("0,0,nan,0.1", "finite"), ("0,0,0,inf", "finite"),
    ("a,b,c,d", "comma-separated"), ("0,0,0,0", "radius R must be positive"), ("-1,0,0,-0.1", "radius R must be positive"),
])
def test_bad_obstacle_values_are_refused(models, tmp_path, refused, value, fragment):
    refused(["rollout", str(models / "line.json"), "-o", str(tmp_path / "o.csv"), "--obstacle", value],
             ["--obstacle", fragment])
    assert not (tmp_path / "o.csv").exists()


def test_obstacles_need_a_3d_translation(models, tmp_path, refused):
    refused(["rollout", str(models / "flat.json"), "-o", str(tmp_path / "o.csv"), "--obstacle", "0,0,0,0.1"],
             ["--obstacle", "3 position columns"])


def test_a_coupling_without_obstacles_is_refused(models, tmp_path, refused):
    refused(["rollout", str(models / "line.json"), "-o", str(tmp_path / "o.csv"), "--coupling", "park"],
             ["coupling", "needs obstacles"])
