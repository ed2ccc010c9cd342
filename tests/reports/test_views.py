"""Camera framing, a run's paths and caption, the replay page's text and time link (no browser needed)."""

import numpy as np
import pytest

from drake_dmp.errors import ParameterError
from drake_dmp.reports import views
from drake_dmp.station import camera, visualization

W, H = 1280, 800


def test_the_framed_points_fill_the_view_up_to_the_margin():
    rng = np.random.default_rng(3)
    points = rng.uniform([0.3, -0.5, 0.75], [1.0, 0.9, 1.1], size=(40, 3))
    for direction in camera.VIEW_DIRECTION.values():
        p_WC, p_WT = camera.camera_pose_for(points, direction)
        pix = camera.project(points, p_WC, p_WT, W, H)
        ndc = np.abs(np.stack([2 * pix[:, 0] / W - 1, 1 - 2 * pix[:, 1] / H], axis=1))
        assert ndc.max() == pytest.approx(1 / camera.MARGIN, abs=1e-6)  # as close as the margin allows
        np.testing.assert_allclose(camera.project([p_WT], p_WC, p_WT, W, H)[0], [W / 2, H / 2], atol=1e-9)
        np.testing.assert_allclose(p_WT, 0.5 * (points.min(0) + points.max(0)))


def test_a_vertical_view_direction_is_refused():
    with pytest.raises(ParameterError, match="direction"):
        camera.camera_pose_for([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], (0.0, 0.0, 1.0))


def test_the_page_gets_the_caption_as_hidden_text_and_the_seek_script_before_body_end():
    page = "<html><head><title>Drake MeshCat</title></head><body><div id='meshcat-pane'></div></body></html>"
    out = views.dress_html(page, "push-one <fast>", ["outcome: success"], [((0, 0, 0, 1), "DMP <executed>")])
    assert out.index('id="drake-dmp-title" hidden') < out.index("URLSearchParams") < out.index("</body>")
    assert "<p>push-one &lt;fast&gt;</p><p>outcome: success</p><p>DMP &lt;executed&gt;</p>" in out
    assert "<title>push-one &lt;fast&gt;</title>" in out  # the browser's tab names the run
    assert 'id="drake-dmp-title"' not in views.dress_html(page) and "<title>Drake MeshCat" in views.dress_html(page)
    with pytest.raises(ParameterError, match="page"):
        views.dress_html("<html></html>")


def test_unknown_path_names_are_refused():
    with pytest.raises(ParameterError, match="paths='planned'"):
        views.draw_paths(object(), planned=np.zeros((3, 3)))


def test_a_run_is_captioned_with_its_task_perturbation_and_outcome():
    from types import SimpleNamespace

    from drake_dmp.reports.replay import new_meshcat
    from drake_dmp.tasks.perturbations import Perturbation

    pert = Perturbation("start", 3, start_offset=(0.015, -0.01, 0.0, 0.0, 0.0, np.radians(4.0)),
                        target_xy=(0.8, -0.3))
    assert views.describe_perturbation(pert) == ("perturbation start: start moved by (+1.5, -1.0, +0.0) cm; "
                                                 "turned by (+0.0, +0.0, +4.0) deg; target at (0.80, -0.30)")
    assert views.describe_perturbation(Perturbation()) == "perturbation nominal: none"
    path = np.stack([np.linspace(0.5, 0.7, 10), np.zeros(10), np.full(10, 0.9)], axis=1)
    executed = SimpleNamespace(t=np.linspace(0.0, 0.9, 10), positions=path)  # 4 pieces of 0.25 s
    outcome = SimpleNamespace(task="push-one", success=False, reason="cube short of the target",
                              cubes=[SimpleNamespace(name="blue", error_xy=0.0123)],
                              log=SimpleNamespace(endpoint=executed))
    meshcat = new_meshcat()
    kw = views.dress_run(meshcat, outcome, path + [0.0, 0.0, 0.01], pert, planned=path - [0.0, 0.0, 0.01])
    assert kw["title"] == "push-one" and kw["lines"][0].startswith("perturbation start")
    assert kw["lines"][1] == "outcome: FAILURE cube short of the target (cube to target: blue 12 mm)"
    assert [text for _, text in kw["legend"]] == ["demonstration", "DMP (planned)", "DMP (executed)"]
    for name in ("demonstration", "plan"):
        assert meshcat.HasPath(f"{views.PATHS}/{name}")
    assert meshcat.HasPath(f"{views.PATHS}/dmp/000") and meshcat.HasPath(f"{views.PATHS}/dmp/003")  # 0.25-s pieces
    assert meshcat.HasPath(visualization.CAPTION)  # the same caption in the scene


