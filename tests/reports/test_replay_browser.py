"""Replays in a real browser: headless Chromium opens an HTML replay offline and takes screenshots.

The replay is a 1.5-s station run (the left hand moves over the table) with the task camera, the
paths (the demonstration's, the DMP's plan and its executed path, growing with the motion) and
the caption in the scene, dressed as ``simulate --html`` dresses a run.  Checked from the
pictures: the table and the hand are drawn where the camera puts them (pixels there differ from a
picture of the empty scene from the same camera), the scene fills a good part of the picture, the
pictures at two animation times (``?t=``) differ, the executed path is drawn at the end of the
motion and not yet at its start, and the caption is drawn once: light with dark text where it
rides with the camera, below the table, clear of the robot; the page's caption text is hidden.

Without Chromium the test skips saying so; under CI (``CI=true``) it fails instead.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.image import imread
from pydrake.math import RigidTransform

from drake_dmp.reports import views
from drake_dmp.reports.replay import new_meshcat, write_html
from drake_dmp.station import visualization
from drake_dmp.station.camera import frame_station, project
from drake_dmp.station.harness import StationHarness
from drake_dmp.tasks.perturbations import Perturbation
from drake_dmp.tasks.teleop import PATH_RGBA

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome")
WIDTH, HEIGHT = 1280, 800
DURATION = 1.5  # s of simulated motion
MOVE = np.array([0.05, -0.30, 0.0])  # the left hand's commanded displacement [m], 10 cm over the table
CHANGED = 0.06  # a pixel "differs" when a colour channel differs by more than this (of 1)
#: Measured (default scene, 1280 x 800): the scene differs from the empty view on 35 % of the
#: picture (with Meshcat's default camera: 4.8 %), the two times on about 9 %.
MIN_SCENE_FRACTION = 0.2
MIN_MOTION_FRACTION = 0.02
def _cyan(picture: np.ndarray) -> np.ndarray:
    """Where ``picture`` has the executed path's colour, as shaded (measured about (0.4, 0.8, 0.88))."""
    r, g, b = picture[..., 0], picture[..., 1], picture[..., 2]
    return (b - r > 0.3) & (g - r > 0.25)


def _chromium() -> str:
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    why = (f"no Chromium on PATH (looked for {', '.join(CHROMIUM_NAMES)}): the browser test needs the "
           "'chromium' package (apt-get install chromium)")
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(why + "; under CI it must run, not skip (.ci/run installs it)")
    pytest.skip(why)


def screenshot(chromium: str, url: str, out) -> np.ndarray:
    """``url`` rendered by headless Chromium with software GL, as an (H, W, 3) float picture."""
    cmd = [chromium, "--headless=new", "--no-sandbox", "--use-gl=angle", "--use-angle=swiftshader",
           "--enable-unsafe-swiftshader", "--disable-gpu-sandbox", f"--window-size={WIDTH},{HEIGHT}",
           "--virtual-time-budget=4000", f"--screenshot={out}", url]
    subprocess.run(cmd, check=True, capture_output=True, timeout=180)
    return imread(str(out))[..., :3]


def _differs(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a - b).max(axis=-1) > CHANGED


def _window(mask: np.ndarray, pixel, half: int = 10) -> np.ndarray:
    c, r = (round(float(v)) for v in pixel)
    assert 0 <= c < mask.shape[1] and 0 <= r < mask.shape[0], f"{pixel} is outside the picture"
    return mask[max(r - half, 0):r + half + 1, max(c - half, 0):c + half + 1]


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    chromium = _chromium()
    folder = tmp_path_factory.mktemp("browser")
    meshcat = new_meshcat()
    run = StationHarness.make("default", meshcat=meshcat)  # add_station frames the camera on the task
    X0 = run.station.initial_endpoint_pose("left")
    meshcat.StartRecording()
    run.fix("baxter.left.X_WE_desired", RigidTransform(X0.rotation(), X0.translation() + MOVE))
    run.advance(DURATION)
    meshcat.StopRecording()
    meshcat.PublishRecording()
    line = X0.translation() + np.linspace(0.0, 1.0, 30)[:, None] * MOVE
    executed = SimpleNamespace(t=np.linspace(0.0, DURATION, 30), positions=line + [0.0, 0.0, 0.01])
    outcome = SimpleNamespace(task="browser test", success=True, reason="", cubes=[],
                              log=SimpleNamespace(endpoint=executed))
    dressed = views.dress_run(meshcat, outcome, demonstration=line + [0.0, 0.04, 0.0], perturbation=Perturbation(),
                              planned=line, recorded=True)
    replay = write_html(meshcat, folder / "replay.html", **dressed)
    empty = new_meshcat()
    camera = frame_station(empty, run.station)  # the same camera on an empty scene
    background = write_html(empty, folder / "empty.html")
    with_text = write_html(empty, folder / "empty_with_text.html", **dressed)  # the same scene, and the text
    urls = {"start": f"{replay.as_uri()}?t=0", "end": f"{replay.as_uri()}?t={DURATION}",
            "empty": background.as_uri(), "empty_with_text": with_text.as_uri()}
    with ThreadPoolExecutor(2) as pool:
        jobs = {k: pool.submit(screenshot, chromium, u, folder / f"{k}.png") for k, u in urls.items()}
        pictures = {k: j.result() for k, j in jobs.items()}
    keep = os.environ.get("DRAKE_DMP_SHOTS")  # a folder to keep the screenshots in, to look at them
    if keep:
        os.makedirs(keep, exist_ok=True)
        for k in urls:
            shutil.copy(folder / f"{k}.png", os.path.join(keep, f"replay_{k}.png"))
    caption = (dressed["title"], dressed["lines"], dressed["legend"])
    return pictures, camera, run.station, X0.translation(), replay, (executed.positions, caption)


def test_the_replay_draws_the_table_and_the_hand(shots):
    pictures, (p_WC, p_WT), station, hand, *_ = shots
    assert pictures["start"].shape[:2] == (HEIGHT, WIDTH)
    drawn = _differs(pictures["start"], pictures["empty"])
    table = station.scenario.table
    table_centre = (*table.xy, table.height)
    for name, point in (("table", table_centre), ("left hand", hand)):
        pixel = project([point], p_WC, p_WT, WIDTH, HEIGHT)[0]
        assert _window(drawn, pixel).mean() > 0.5, f"nothing drawn at the {name} ({pixel})"
    assert drawn.mean() > MIN_SCENE_FRACTION, f"the scene fills only {drawn.mean():.1%} of the picture"


def test_two_animation_times_differ_where_the_hand_moved(shots):
    pictures, (p_WC, p_WT), _, hand, *_ = shots
    moved = _differs(pictures["start"], pictures["end"])
    assert moved.mean() > MIN_MOTION_FRACTION, f"only {moved.mean():.2%} of the picture changed"
    assert _window(moved, project([hand], p_WC, p_WT, WIDTH, HEIGHT)[0], half=25).mean() > 0.2


def test_the_page_carries_the_caption_as_hidden_text_and_the_time_link(shots):
    text = shots[4].read_text()
    assert '<div id="drake-dmp-title" hidden><p>browser test</p>' in text and "<p>outcome: success</p>" in text
    assert "<title>browser test</title>" in text
    assert "URLSearchParams" in text and text.rstrip().endswith("</html>")


def test_the_executed_path_grows_with_the_motion(shots):
    pictures, (p_WC, p_WT), *_, (executed, _) = shots
    # two thirds of the way: drawn at the end, not yet at the start (the hand is elsewhere then)
    pixel = project([executed[20]], p_WC, p_WT, WIDTH, HEIGHT)[0]
    at_start, at_end = (_window(_cyan(pictures[k]), pixel, half=6).mean() for k in ("start", "end"))
    assert at_end > 0.05 and at_start < 0.2 * at_end, f"executed path pixels: start {at_start:.0%}, end {at_end:.0%}"


def test_without_chromium_it_skips_saying_why_but_fails_under_ci(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="must run, not skip"):
        _chromium()
    monkeypatch.delenv("CI")
    with pytest.raises(pytest.skip.Exception, match="no Chromium on PATH"):
        _chromium()


def caption_box(caption, width: int = WIDTH, height: int = HEIGHT, fov_deg: float = 75.0):
    """The caption's pixel rectangle ``(col0, row0, col1, row1)`` from its place in the camera frame."""
    w, h = visualization.caption_size(visualization.caption_picture(*caption))
    tan_v = np.tan(np.radians(fov_deg) / 2.0) * visualization.CAPTION_DEPTH
    tan_h = tan_v * width / height
    cols = [(1.0 + x / tan_h) * width / 2.0 for x in (-w / 2.0, w / 2.0)]
    rows = [(1.0 - y / tan_v) * height / 2.0 for y in (visualization.CAPTION_BOTTOM + h, visualization.CAPTION_BOTTOM)]
    return round(cols[0]), round(rows[0]), round(cols[1]), round(rows[1])


def assert_caption_drawn(picture, caption, camera, clear_of) -> None:
    """``caption`` ``(title, lines, legend)`` is drawn in ``picture``, light with dark text, where
    it rides with the camera, and covers none of the points ``clear_of``."""
    c0, r0, c1, r1 = caption_box(caption)
    assert 0 <= c0 < c1 <= WIDTH and 0 <= r0 < r1 <= HEIGHT
    inner = picture[r0 + 5:r1 - 5, c0 + 5:c1 - 5]
    light, dark = inner.min(axis=-1) > 0.8, inner.max(axis=-1) < 0.35
    assert light.mean() > 0.6, f"the caption's box is light on only {light.mean():.0%} of its place"
    assert 0.01 < dark.mean() < 0.4, f"dark (text) pixels: {dark.mean():.1%} of the caption"
    for point in clear_of:
        col, row = project([point], *camera, WIDTH, HEIGHT)[0]
        assert not (c0 <= col <= c1 and r0 <= row <= r1), f"the caption covers {point}"


def _clear_of(station, hand):
    """The table's centre and both hands: what a caption must not cover."""
    table = station.scenario.table
    return (*table.xy, table.height), hand, station.initial_endpoint_pose("right").translation()


def test_the_caption_is_drawn_once_readable_below_the_robot(shots):
    pictures, camera, station, hand, _, (_, caption) = shots
    assert_caption_drawn(pictures["start"], caption, camera, _clear_of(station, hand))


def test_the_pages_caption_text_is_not_drawn(shots):
    pictures = shots[0]
    shown = _differs(pictures["empty"], pictures["empty_with_text"])
    assert not shown.any(), f"the hidden caption text changed {shown.sum()} pixels"


@pytest.fixture(scope="module")
def teleop_shot(tmp_path_factory):
    """A 2-s teleop recording (the left hand driven 0.2 m along -y), its HTML replay and a screenshot
    of it once played."""
    from drake_dmp.tasks.teleop import TeleopConfig, TeleopRecorder, teleop_caption

    chromium = _chromium()
    folder = tmp_path_factory.mktemp("teleop")
    rec = TeleopRecorder("one_cube", TeleopConfig(target_realtime_rate=0.0), meshcat=new_meshcat())
    y = rec.slider_names["y"]
    rec.meshcat.SetSliderValue(y, rec.meshcat.GetSliderValue(y) - 0.2)
    states = []
    show = rec.show_state
    rec.show_state = lambda state: (states.append(state), show(state))
    result = rec.record(duration=2.0, path=folder / "teleop.csv", html=folder / "teleop.html")
    picture = screenshot(chromium, (folder / "teleop.html").as_uri(), folder / "teleop.png")
    keep = os.environ.get("DRAKE_DMP_SHOTS")
    if keep:
        shutil.copy(folder / "teleop.png", os.path.join(keep, "teleop_replay.png"))
    caption = (*teleop_caption(rec.scene, "left", states[-1]), [(PATH_RGBA, "recorded path")])
    camera = frame_station(new_meshcat(), rec.station, "left")  # the teleop view's camera
    return picture, caption, camera, rec.station, result.demo.positions


def test_a_teleop_replay_shows_its_caption_and_the_recorded_path(teleop_shot):
    picture, caption, camera, station, path = teleop_shot
    assert caption[1][-1].startswith("stopped by duration after 2.00 s") and "saved" in caption[1][-1]
    assert_caption_drawn(picture, caption, camera, _clear_of(station, path[-1]))
    middle = path[np.argmin(np.abs(path[:, 1] - 0.5 * (path[0, 1] + path[-1, 1])))]  # half-way along y
    dark = picture.max(axis=-1) < 0.3
    assert _window(dark, project([middle], *camera, WIDTH, HEIGHT)[0], half=4).mean() > 0.05, "no recorded path"
