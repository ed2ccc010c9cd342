"""Video encoding (MP4 through ffmpeg, GIF through Pillow) and the VTK camera's frames."""

import shutil
import subprocess

import numpy as np
import pytest

from drake_dmp.errors import ParameterError
from drake_dmp.reports.video import VideoWriter
from drake_dmp.station.video_camera import VideoCamera


def _frames(n, width=64, height=48):
    for k in range(n):
        rgb = np.full((height, width, 3), 40 * k % 255, dtype=np.uint8)
        rgb[:, : width // 2] = 200
        yield rgb


@pytest.mark.skipif(shutil.which("ffprobe") is None, reason="no ffprobe to read the MP4 back")
def test_mp4_has_the_stated_size_rate_and_frame_count(tmp_path):
    path = tmp_path / "run.mp4"
    with VideoWriter(path, VideoCamera(64, 48, fps=10)) as video:
        for rgb in _frames(7):
            video.add(rgb)
    probe = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v", "-count_frames", "-show_entries",
                            "stream=width,height,r_frame_rate,nb_read_frames", "-of", "csv=p=0", str(path)],
                           capture_output=True, text=True, check=True).stdout.strip()
    assert probe == "64,48,10/1,7"


def test_a_failed_run_leaves_no_partial_video(tmp_path):
    path = tmp_path / "run.gif"
    with pytest.raises(RuntimeError), VideoWriter(path, VideoCamera(64, 48, fps=10)) as video:
        video.add(next(_frames(1)))
        raise RuntimeError("simulation failed")
    assert not path.exists()


def test_camera_options_are_checked():
    with pytest.raises(ParameterError, match="video.width"):
        VideoCamera(8, 48)
    with pytest.raises(ParameterError, match="video.fps"):
        VideoCamera(64, 48, fps=float("nan"))
    with pytest.raises(ParameterError, match="--video"):
        VideoWriter("run.webm")


def test_vtk_camera_sees_robot_table_and_cubes():
    """One rendered frame of the default station: the table's wood, a cube's colour and Baxter's red."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    from drake_dmp.station.builder import add_station
    from drake_dmp.station.scenario import load_scenario
    from drake_dmp.station.video_camera import add_video_camera

    frames = []
    builder = DiagramBuilder()
    station = add_station(builder, load_scenario("default"))
    recorder = add_video_camera(builder, station, VideoCamera(160, 120, fps=10), frames.append, side="left")
    sim = Simulator(builder.Build())
    station.set_initial_conditions(sim.get_mutable_context())
    sim.AdvanceTo(0.15)
    assert recorder.frames == len(frames) == 2 and frames[0].shape == (120, 160, 3)
    rgb = frames[0].astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    share = {"red (Baxter)": np.mean((r > 120) & (g < 60) & (b < 60)),
             "brown (table)": np.mean((r > 90) & (r < 160) & (g > 60) & (g < 110) & (b < 70)),
             "green (target)": np.mean((g > 120) & (r < 100) & (b < 100))}
    assert all(v > 0.002 for v in share.values()), share
