"""The task CLI contract: ``drake-dmp simulate`` prints one JSON object and exits 1 on failure."""

import json

import pytest

from drake_dmp.cli import main


def test_simulate_off_table_target_is_a_failure(capsys):
    code = main(["simulate", "pick-place", "--target-xy", "0.75,0.9", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 1 and out["success"] is False and out["task"] == "pick-place"
    assert out["cube_errors"]["blue"] > 0.3  # nowhere near the impossible target
    assert out["sim_seconds"] > 0 and out["wall_seconds"] > 0


def _strict(text: str):
    """json.loads that rejects NaN/Infinity (not JSON, RFC 8259)."""
    def bad(name):
        raise ValueError(f"non-JSON constant {name}")
    return json.loads(text, parse_constant=bad)


def test_simulate_reach_json_is_strict_json_with_null_cube_error(tmp_path, capsys):
    code = main(["simulate", "reach", "--json", "--figures", str(tmp_path / "figs")])
    out = _strict(capsys.readouterr().out)
    for name in ("paths.png", "monitor.png"):  # the thesis's figures of this very run
        assert (tmp_path / "figs" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert code == 0 and out["success"] is True
    assert out["cube_error_max"] is None and out["cube_error_mean"] is None and out["cube_errors"] == {}
    assert out["warnings"] == []  # the scripted demonstration suits the arm
    assert 0 <= out["reach"]["position_error"] < 0.015 and out["reach"]["pointing_error_deg"] < 10


def test_validate_reach_rows_carry_the_reach_errors(tmp_path, capsys):
    import csv

    from drake_dmp.dmp.model import load

    code = main(["validate", "--tasks", "reach", "--sets", "nominal", "--seeds", "1", "--workers", "1",
                 "--phase-stop", "--out", str(tmp_path)])
    assert code == 0
    (row,) = list(csv.DictReader((tmp_path / "results.csv").read_text().splitlines()))
    assert row["cube_error_max"] == "" and "nan" not in row.values() and row["warnings"] == ""
    assert 0 <= float(row["reach_position_error"]) < 0.015 and float(row["reach_pointing_error_deg"]) < 10
    # --phase-stop reached the case: its run has the coupled execution's 3 s of extra settling
    duration = load(tmp_path / "models" / "reach.json").duration
    assert abs(float(row["sim_seconds"]) - (duration + 1.5 + 3.0)) < 0.05
    md = (tmp_path / "summary.md").read_text()
    line = next(x for x in md.splitlines() if x.startswith("| reach | nominal"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert "nan" not in line and cells[5:7] == ["-", "-"]
    assert abs(float(cells[7]) - 1000 * float(row["reach_position_error"])) < 0.06
    assert (tmp_path / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"  # the sweep figure


def test_simulate_video_gif_films_the_run_with_captioned_replay(tmp_path, capsys):
    import numpy as np
    from PIL import Image, ImageSequence

    gif, page = tmp_path / "reach.gif", tmp_path / "reach.html"
    code = main(["simulate", "reach", "--json", "--video", str(gif), "--video-size", "96x72", "--video-fps", "3",
                 "--html", str(page)])
    out = _strict(capsys.readouterr().out)
    assert code == 0
    n = int(out["sim_seconds"] * 3 + 1e-9) + 1  # t = 0, 1/3 s, ... up to the end
    assert out["video"] == {"path": str(gif), "frames": n, "width": 96, "height": 72, "fps": 3.0}
    with Image.open(gif) as im:  # Pillow merges repeated frames into one of longer duration
        durations = [f.info["duration"] for f in ImageSequence.Iterator(im)]
        frames = [np.asarray(f.convert("RGB"), dtype=float) for f in ImageSequence.Iterator(im)]
    assert sum(durations) == pytest.approx(n * 1000 / 3, rel=0.02)  # GIF's unit: 10 ms
    assert frames[0].shape == (72, 96, 3)
    assert all(f.std() > 10 for f in frames)  # robot, table and background, not a blank picture
    assert np.abs(frames[-1] - frames[0]).mean() > 1.0  # the arm moved
    text = page.read_text()
    assert 'id="drake-dmp-title" hidden' in text and "outcome: success" in text and "demonstration" in text
    assert "DMP (planned)" in text and "DMP (executed)" in text  # execute's plan reached the replay


def test_simulate_video_rejects_unknown_format_before_running(tmp_path, capsys):
    code = main(["simulate", "reach", "--video", str(tmp_path / "run.avi")])
    assert code == 2 and "--video" in capsys.readouterr().err


def test_simulate_meshcat_shows_the_caption_and_the_demonstration_before_the_run(capsys):
    from types import SimpleNamespace

    import numpy as np

    from drake_dmp.cli.tasks import _meshcat, _plan_shower
    from drake_dmp.reports import views
    from drake_dmp.station.visualization import CAPTION
    from drake_dmp.tasks.perturbations import Perturbation

    assert _meshcat(SimpleNamespace(meshcat=False, html=None, task="reach"), None, None) is None
    path = np.stack([np.linspace(0.5, 0.7, 10), np.zeros(10), np.full(10, 0.9)], axis=1)
    meshcat = _meshcat(SimpleNamespace(meshcat=True, html=None, task="reach"), path, Perturbation())
    assert meshcat.web_url() in capsys.readouterr().err
    assert meshcat.HasPath(CAPTION) and meshcat.HasPath(f"{views.PATHS}/demonstration")
    assert not meshcat.HasPath(f"{views.PATHS}/dmp")  # drawn once the run is over
    plans = []
    _plan_shower(SimpleNamespace(meshcat=True, task="reach"), meshcat, SimpleNamespace(positions=path),
                 Perturbation(), plans)(path + [0.0, 0.0, 0.01])  # execute's plan, before the run
    assert len(plans) == 1 and meshcat.HasPath(f"{views.PATHS}/plan")
