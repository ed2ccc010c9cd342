"""A fixed camera rendering the station with Drake's VTK renderer, its frames handed to a sink.

:func:`add_video_camera` adds a ``RenderEngineVtk`` to the station's SceneGraph, an ``RgbdSensor``
whose colour camera comes from a ``CameraConfig`` (size, vertical field of view),
posed like the Meshcat view of :func:`.camera.station_view`, and a :class:`FrameRecorder` that
reads the colour image at the camera's frame rate (a periodic publish event) and passes each
frame, as an ``(height, width, 3)`` uint8 RGB array, to a sink (e.g. a video encoder of
:mod:`drake_dmp.reports.video`).  Nothing of this is in a diagram built without a camera.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import MakeRenderEngineVtk, RenderEngineVtkParams
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.sensors import CameraConfig, ImageRgba8U, RgbdSensor

from ..errors import ParameterError, field_error
from ..systems.collectable import LeafSystem
from .camera import station_view

RENDERER = "drake_dmp.video"
BACKGROUND = (0.93, 0.94, 0.96)  # RGB, a light grey


@dataclass(frozen=True)
class VideoCamera:
    """Picture size in pixels, frames per second and vertical field of view of the video camera."""

    width: int = 640
    height: int = 480
    fps: float = 15.0
    fov_deg: float = 60.0

    def __post_init__(self):
        for name in ("width", "height"):
            v = getattr(self, name)
            if not (isinstance(v, (int, np.integer)) and 16 <= v <= 4096):
                raise field_error(ParameterError, f"video.{name}", v, "must be a whole number of pixels in [16, 4096]")
        if not (np.isfinite(self.fps) and 0.0 < self.fps <= 120.0):
            raise field_error(ParameterError, "video.fps", self.fps, "must be in (0, 120] frames per second")
        if not (np.isfinite(self.fov_deg) and 5.0 <= self.fov_deg <= 150.0):
            raise field_error(ParameterError, "video.fov_deg", self.fov_deg, "must be in [5, 150] degrees")


class FrameRecorder(LeafSystem):
    """Reads an RGBA image at ``fps`` (first at t = 0) and calls ``sink(rgb)`` with a copy of it."""

    def __init__(self, fps: float, sink):
        super().__init__()
        self.set_name("video.recorder")
        self._sink = sink
        self.image_port = self.DeclareAbstractInputPort("color_image", AbstractValue.Make(ImageRgba8U()))
        self.DeclarePeriodicPublishEvent(1.0 / fps, 0.0, self._capture)
        self.frames = 0

    def _capture(self, context):
        image = self.image_port.Eval(context)
        self._sink(np.array(image.data[:, :, :3], dtype=np.uint8, copy=True))
        self.frames += 1


def camera_pose(p_WC, p_WT) -> RigidTransform:
    """The pose of a Drake camera (x right, y down, z forward) at ``p_WC`` looking at ``p_WT``, z up."""
    forward = np.asarray(p_WT, dtype=float) - np.asarray(p_WC, dtype=float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    return RigidTransform(RotationMatrix(np.column_stack([right, down, forward])), np.asarray(p_WC, dtype=float))


def add_video_camera(builder, station, camera: VideoCamera, sink, side: str | None = None) -> FrameRecorder:
    """Add the VTK renderer, a camera framing ``station`` (for arm ``side``) and a frame recorder.

    Parameters
    ----------
    builder : pydrake.systems.framework.DiagramBuilder
        The builder holding ``station``.
    station : Station
        From :func:`drake_dmp.station.builder.add_station`.
    camera : VideoCamera
        Size, frame rate and field of view.
    sink : callable
        Called with each frame, an ``(height, width, 3)`` uint8 RGB array.
    side : str or None
        The arm the view turns towards (see :func:`.camera.station_view`).

    Returns
    -------
    FrameRecorder
        The system that calls ``sink``; its ``frames`` counts the frames passed.
    """
    scene_graph = station.scene_graph
    if not scene_graph.HasRenderer(RENDERER):
        scene_graph.AddRenderer(RENDERER, MakeRenderEngineVtk(RenderEngineVtkParams(default_clear_color=BACKGROUND)))
    p_WC, p_WT = station_view(station, side, camera.fov_deg, camera.width / camera.height)
    X_WC = camera_pose(p_WC, p_WT)
    config = CameraConfig(width=camera.width, height=camera.height, fps=camera.fps, renderer_name=RENDERER,
                          name="video.camera")
    config.focal = CameraConfig.FovDegrees(y=camera.fov_deg)
    color, depth = config.MakeCameras()
    world = station.plant.GetBodyFrameIdOrThrow(station.plant.world_body().index())
    sensor = builder.AddNamedSystem("video.camera", RgbdSensor(world, X_WC, color, depth))
    builder.Connect(scene_graph.get_query_output_port(), sensor.query_object_input_port())
    recorder = builder.AddSystem(FrameRecorder(camera.fps, sink))
    builder.Connect(sensor.color_image_output_port(), recorder.image_port)
    return recorder
