"""Frame sources: a video file, a camera device (OpenCV VideoCapture) or an Intel RealSense
(`pyrealsense2`, optional). Each yields (frame index, capture time in s, BGR image).

Times: a video file's frame k is at k / fps (the file's own clock, starting at 0); a live device's
frames are stamped with the wall clock (Unix time) when they were read.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Iterator

import numpy as np

from ..formats import FormatError

Frame = tuple[int, float, np.ndarray]


class VideoFile:
    """A video file through OpenCV (any container/codec its FFmpeg build reads)."""

    def __init__(self, path: str | Path):
        import cv2
        self.path = Path(path)
        if not self.path.is_file():
            raise FormatError(self.path, "", None, "no such file")
        self.cap = cv2.VideoCapture(str(self.path))
        ok, first = self.cap.read() if self.cap.isOpened() else (False, None)
        if not ok:
            raise FormatError(self.path, "", None, "not a readable video (OpenCV cannot decode a frame)")
        self.fps = float(self.cap.get(cv2.CAP_PROP_FPS))
        if not self.fps > 0:
            raise FormatError(self.path, "", None, "the video has no frame rate")
        self.first = first
        self.size = (first.shape[1], first.shape[0])
        self.frames = int(self.cap.get(cv2.CAP_PROP_FRAME_COUNT))     # 0 or an estimate for some codecs

    def __iter__(self) -> Iterator[Frame]:
        k, img = 0, self.first
        while img is not None:
            yield k, k / self.fps, img
            ok, img = self.cap.read()
            img = img if ok else None
            k += 1
        self.cap.release()


class Device:
    """A camera through OpenCV VideoCapture (index or URL), stamped with the wall clock."""

    def __init__(self, device: str, size: tuple[int, int] | None = None):
        import cv2
        self.name = device
        self.cap = cv2.VideoCapture(int(device) if device.isdigit() else device)
        if size is not None:
            self.cap.set(cv2.CAP_PROP_FRAME_WIDTH, size[0])
            self.cap.set(cv2.CAP_PROP_FRAME_HEIGHT, size[1])
        ok, first = self.cap.read() if self.cap.isOpened() else (False, None)
        if not ok:
            raise FormatError(device, "", None, "cannot open the camera device (OpenCV VideoCapture)")
        self.first, self.t_first = first, time.time()
        self.size = (first.shape[1], first.shape[0])

    def __iter__(self) -> Iterator[Frame]:
        k, img, t = 0, self.first, self.t_first
        try:
            while True:
                yield k, t, img
                ok, img = self.cap.read()
                t = time.time()
                if not ok:
                    return
                k += 1
        finally:
            self.cap.release()


class RealSense:
    """The colour stream of an Intel RealSense (`pip install extretarget[realsense]`), stamped with the
    wall clock. Its intrinsics still come from camera.yaml (`rs-enumerate-devices -c` prints them)."""

    def __init__(self, size: tuple[int, int] = (640, 480), fps: int = 30, serial: str | None = None):
        try:
            import pyrealsense2 as rs
        except ImportError as e:
            raise FormatError("realsense", "", None, f"pyrealsense2 is not usable ({e}); "
                              "pip install pyrealsense2 (the realsense extra)") from None
        self.rs, self.size = rs, size
        cfg = rs.config()
        if serial:
            cfg.enable_device(serial)
        cfg.enable_stream(rs.stream.color, size[0], size[1], rs.format.bgr8, fps)
        self.pipe = rs.pipeline()
        try:
            self.pipe.start(cfg)
        except RuntimeError as e:
            raise FormatError("realsense", "", None, f"cannot start the colour stream: {e}") from None

    def __iter__(self) -> Iterator[Frame]:
        k = 0
        try:
            while True:
                frames = self.pipe.wait_for_frames()
                t = time.time()
                color = frames.get_color_frame()
                if color:
                    yield k, t, np.asanyarray(color.get_data())
                    k += 1
        finally:
            self.pipe.stop()


def open_source(video: Path | None = None, device: str | None = None, size: tuple[int, int] | None = None):
    """A video file, or a device: an OpenCV index/URL, or `realsense[:SERIAL]`."""
    if (video is None) == (device is None):
        raise ValueError("give exactly one of a video file or a device")
    if video is not None:
        return VideoFile(video)
    if device.startswith("realsense"):
        serial = device.partition(":")[2] or None
        return RealSense(size or (640, 480), serial=serial)
    return Device(device, size)
