"""Drawing in Meshcat besides the scene: path tubes (whole and growing) and the caption quad."""

import numpy as np
import pytest
from pydrake.geometry import Meshcat

from drake_dmp.errors import ParameterError
from drake_dmp.station import visualization


def test_tube_vertices_lie_at_the_radius_around_the_path():
    t = np.linspace(0.0, np.pi, 25)
    path = np.stack([np.cos(t), np.sin(t), 0.2 * t], axis=1)
    vertices, faces = visualization.tube_mesh(path, radius=0.01, sides=6)
    assert vertices.shape == (3, 25 * 6) and faces.shape == (3, 2 * 24 * 6)
    assert faces.dtype == np.int32 and faces.min() == 0 and faces.max() == 25 * 6 - 1
    ring = vertices.T.reshape(25, 6, 3) - path[:, None]
    np.testing.assert_allclose(np.linalg.norm(ring, axis=-1), 0.01, rtol=1e-12)
    with pytest.raises(ParameterError, match="points"):
        visualization.tube_mesh(np.zeros((5, 3)))


def test_the_caption_picture_has_the_title_lines_and_legend_colours():
    legend = [((0.15, 0.15, 0.15, 1.0), "demonstration"), ((0.0, 0.75, 0.95, 1.0), "DMP (executed)")]
    picture = np.asarray(visualization.caption_picture("reach", ["perturbation nominal: none", "outcome: running ..."],
                                                       legend).convert("RGB"), dtype=float)
    rows = 1 + 2 + 2
    assert picture.shape[0] == rows * round(1.35 * visualization.CAPTION_FONT) + 2 * visualization.CAPTION_PAD
    assert (picture.min(axis=-1) < 80).mean() > 0.02  # dark text on the light box
    for rgba, name in legend:
        rgb = 255 * np.asarray(rgba[:3])
        assert (np.abs(picture - rgb).max(axis=-1) < 2).sum() > 50, f"no legend bar of {name}"


def test_the_caption_is_a_textured_quad_riding_with_the_camera(tmp_path):
    meshcat = Meshcat()
    picture = visualization.show_caption(meshcat, "push-one", ["outcome: success"], [((0, 0, 1, 1), "dmp")],
                                         folder=tmp_path)
    assert meshcat.HasPath(visualization.CAPTION) and visualization.CAPTION.startswith("/Cameras/default/")
    assert "map_Kd caption.png" in (tmp_path / "caption.mtl").read_text()
    assert (tmp_path / "caption.obj").read_text().count("\nf ") == 2 and picture.size[0] > picture.size[1]
    visualization.show_caption(meshcat, "push-one", ["outcome: FAILURE"])  # replaced, e.g. once the outcome is known
    assert meshcat.HasPath(visualization.CAPTION) and len(meshcat.StaticHtml()) > 1e5


def test_a_growing_path_is_drawn_in_pieces_and_sends_only_the_new_ones():
    meshcat = Meshcat()
    t = np.arange(21) * 0.05  # 1 s: pieces of 0.25 s
    p = np.stack([np.linspace(0.5, 0.7, 21), np.zeros(21), np.full(21, 0.9)], axis=1)
    assert visualization.draw_growing_tube(meshcat, "path", t[:3], np.repeat(p[:1], 3, 0), (0, 0, 0, 1)) == 0  # still
    assert visualization.draw_growing_tube(meshcat, "path", t, p, (0, 0, 0, 1)) == 4
    assert meshcat.HasPath("path/000") and meshcat.HasPath("path/003") and not meshcat.HasPath("path/004")
    assert visualization.draw_growing_tube(meshcat, "path", t, p, (0, 0, 0, 1), since=0.8) == 1  # the last piece
    # in a recording, each piece turns visible at its time (seen in tests/reports/test_replay_browser.py)
    meshcat.StartRecording()
    meshcat.StopRecording()
    assert visualization.draw_growing_tube(meshcat, "path", t, p, (0, 0, 0, 1), recorded=True) == 4


def test_a_long_caption_line_is_wrapped_not_shrunk():
    short = visualization.caption_picture("t", ["x" * 40])
    long = visualization.caption_picture("t", ["word " * 30])
    assert long.height > short.height and long.width <= visualization.CAPTION_WRAP * visualization.CAPTION_FONT
    assert visualization.caption_size(long)[0] < visualization.CAPTION_MAX_WIDTH  # the font keeps its size
