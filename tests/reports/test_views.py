"""Camera framing, path tubes and the replay page's title and time link (no browser needed)."""

import numpy as np
import pytest

from drake_dmp.errors import ParameterError
from drake_dmp.reports import views
from drake_dmp.station import camera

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


def test_tube_vertices_lie_at_the_radius_around_the_path():
    t = np.linspace(0.0, np.pi, 25)
    path = np.stack([np.cos(t), np.sin(t), 0.2 * t], axis=1)
    vertices, faces = views.tube_mesh(path, radius=0.01, sides=6)
    assert vertices.shape == (3, 25 * 6) and faces.shape == (3, 2 * 24 * 6)
    assert faces.dtype == np.int32 and faces.min() == 0 and faces.max() == 25 * 6 - 1
    ring = vertices.T.reshape(25, 6, 3) - path[:, None]
    np.testing.assert_allclose(np.linalg.norm(ring, axis=-1), 0.01, rtol=1e-12)
    with pytest.raises(ParameterError, match="points"):
        views.tube_mesh(np.zeros((5, 3)))


def test_the_page_gets_an_escaped_title_and_the_seek_script_before_body_end():
    page = "<html><body><div id='meshcat-pane'></div></body></html>"
    out = views.dress_html(page, "push-one <fast>", ["outcome: success"], ["<span>x</span> legend"])
    assert out.index('id="drake-dmp-title"') < out.index("URLSearchParams") < out.index("</body>")
    assert "push-one &lt;fast&gt;" in out and "<span>x</span> legend" in out
    assert 'id="drake-dmp-title"' not in views.dress_html(page)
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
    outcome = SimpleNamespace(task="push-one", success=False, reason="cube short of the target",
                              cubes=[SimpleNamespace(name="blue", error_xy=0.0123)],
                              log=SimpleNamespace(endpoint=SimpleNamespace(positions=path)))
    meshcat = new_meshcat()
    kw = views.dress_run(meshcat, outcome, path + [0.0, 0.0, 0.01], pert)
    assert kw["title"] == "push-one" and kw["lines"][0].startswith("perturbation start")
    assert kw["lines"][1] == "outcome: FAILURE cube short of the target (cube to target: blue 12 mm)"
    assert len(kw["legend"]) == 2 and "demonstration" in kw["legend"][0] and "DMP" in kw["legend"][1]
    assert meshcat.HasPath(f"{views.PATHS}/demonstration") and meshcat.HasPath(f"{views.PATHS}/dmp")
    assert meshcat.HasPath(views.CAPTION)  # the same caption in the scene


def test_the_caption_picture_has_the_title_lines_and_legend_colours():
    picture = np.asarray(views.caption_picture("reach", ["perturbation nominal: none", "outcome: running ..."],
                                               ["demonstration", "dmp"]).convert("RGB"), dtype=float)
    rows = 1 + 2 + 2
    assert picture.shape[0] == rows * round(1.35 * views.CAPTION_FONT) + 2 * views.CAPTION_PAD
    assert (picture.min(axis=-1) < 80).mean() > 0.02  # dark text on the light box
    for name in ("demonstration", "dmp"):
        rgb = 255 * np.asarray(views.PATH_STYLE[name][0][:3])
        assert (np.abs(picture - rgb).max(axis=-1) < 2).sum() > 50, f"no legend bar of {name}"


def test_the_caption_is_a_textured_quad_riding_with_the_camera(tmp_path):
    from drake_dmp.reports.replay import new_meshcat

    meshcat = new_meshcat()
    picture = views.show_caption(meshcat, "push-one", ["outcome: success"], ["dmp"], folder=tmp_path)
    assert meshcat.HasPath(views.CAPTION) and views.CAPTION.startswith("/Cameras/default/")
    assert "map_Kd caption.png" in (tmp_path / "caption.mtl").read_text()
    assert (tmp_path / "caption.obj").read_text().count("\nf ") == 2 and picture.size[0] > picture.size[1]
    views.show_caption(meshcat, "push-one", ["outcome: FAILURE"])  # replaced, e.g. once the outcome is known
    assert meshcat.HasPath(views.CAPTION) and len(meshcat.StaticHtml()) > 1e5
