"""Videos of a run: frames from :mod:`drake_dmp.station.video_camera` encoded as MP4 or GIF.

MP4 (H.264, ``yuv420p`` so that browsers and slide software play it) is encoded by the ``ffmpeg``
program, fed raw RGB frames through a pipe while the simulation runs, so no frame is kept in
memory; GIF is written by Pillow (a matplotlib dependency) from the frames, each reduced to a
256-colour palette as it arrives; GIF counts frame durations in 10 ms, so 15 fps plays at 70 ms per
frame (14.3 fps) and Pillow merges repeated frames into one of longer duration.
"""

from __future__ import annotations

import logging
import shutil
import subprocess
from pathlib import Path

import numpy as np
from PIL import Image

from ..errors import ParameterError, field_error
from ..station.video_camera import VideoCamera

log = logging.getLogger(__name__)
FORMATS = (".mp4", ".gif")
FFMPEG_TIMEOUT = 120.0  # s to finish encoding after the last frame


def check_video_path(path) -> Path:
    """``path`` if a video can be written there: a known suffix, an existing folder, ffmpeg for MP4."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise field_error(ParameterError, "--video", str(path), f"must end in one of {FORMATS}")
    if not path.parent.is_dir():
        raise field_error(ParameterError, "--video", str(path), f"folder {str(path.parent)!r} does not exist")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise field_error(ParameterError, "--video", str(path),
                          "MP4 needs the ffmpeg program (apt-get install ffmpeg); .gif needs none")
    return path


class VideoWriter:
    """A frame sink writing ``path`` (``.mp4`` or ``.gif``) at ``camera``'s size and frame rate.

    Use as ``execute(..., video=writer)`` (the writer is the sink: :meth:`add` per frame), then
    :meth:`close`, or as a context manager.
    """

    def __init__(self, path, camera: VideoCamera | None = None):
        self.path = check_video_path(path)
        self.camera = camera or VideoCamera()
        self.frames = 0
        self._gif: list[Image.Image] | None = [] if self.path.suffix.lower() == ".gif" else None
        self._ffmpeg = None
        if self._gif is None:
            c = self.camera
            self._ffmpeg = subprocess.Popen(
                [shutil.which("ffmpeg"), "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
                 "-s", f"{c.width}x{c.height}", "-r", f"{c.fps:g}", "-i", "-",
                 "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "23", "-preset", "veryfast",
                 "-movflags", "+faststart", str(self.path)],
                stdin=subprocess.PIPE, stderr=subprocess.PIPE)

    def add(self, rgb: np.ndarray) -> None:
        """Append one ``(height, width, 3)`` uint8 frame."""
        if self._gif is not None:
            self._gif.append(Image.fromarray(rgb).quantize(colors=256, method=Image.Quantize.MEDIANCUT))
        else:
            self._ffmpeg.stdin.write(np.ascontiguousarray(rgb, dtype=np.uint8).tobytes())
        self.frames += 1

    __call__ = add

    def close(self) -> Path:
        """Finish the file; returns its path (raises if ffmpeg failed or no frame came)."""
        if self._ffmpeg is not None:
            _, err = self._ffmpeg.communicate(timeout=FFMPEG_TIMEOUT)
            if self._ffmpeg.returncode != 0:
                raise RuntimeError(f"ffmpeg failed writing {self.path}: {err.decode(errors='replace').strip()}")
            self._ffmpeg = None
        elif self._gif is not None:
            if not self._gif:
                raise RuntimeError(f"no frame to write into {self.path}")
            self._gif[0].save(self.path, save_all=True, append_images=self._gif[1:], loop=0,
                              duration=10 * max(1, round(100.0 / self.camera.fps)))
            self._gif = None
        log.info("wrote %s (%d frames, %dx%d at %g fps)", self.path, self.frames, self.camera.width,
                 self.camera.height, self.camera.fps)
        return self.path

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if exc[0] is None:
            self.close()
        else:  # no partial video left behind
            if self._ffmpeg is not None:
                self._ffmpeg.kill()
                self._ffmpeg.wait()
            self.path.unlink(missing_ok=True)
        return False
