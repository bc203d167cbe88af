"""A whole video tracked: per object, the pose of every frame it was seen in, as a world-frame
`tracker_log.Track` (the input of `record-demo --from-video`; frames where it was not seen leave gaps)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from ..demos import tracker_log
from ..formats import FormatError
from .config import Camera, TagSet
from .tracker import TagTracker, TrackerParams


@dataclass
class TrackedVideo:
    """Per frame of the video (n frames): time, and for one object whether it was seen and where."""

    object: str
    t: np.ndarray            # (n,) s, frame index / fps
    seen: np.ndarray         # (n,) bool
    xyz: np.ndarray          # (n, 3) m in W, NaN where not seen
    quat: np.ndarray         # (n, 4) xyzw, NaN where not seen
    n_tags: np.ndarray       # (n,) tags fused
    rejected: np.ndarray     # (n,) visible tags rejected as outliers
    seconds: float           # wall time spent tracking (decoding included)
    cpu_seconds: float       # process CPU time of the same

    def track(self, source: str = "") -> tracker_log.Track:
        """The seen frames as a Track (times from 0 = the first frame of the video, gaps kept);
        `lines` holds the frame indices."""
        idx = np.flatnonzero(self.seen)
        if idx.size == 0:
            raise FormatError(source, "", None, f"the object {self.object!r} was not seen in any frame")
        tr = tracker_log.Track(self.t[idx], self.xyz[idx], self.quat[idx], idx)
        prefix = f"{source}: " if source else ""
        tr.warnings = [f"{prefix}{w}" for w in tracker_log.track_warnings(tr.t, tr.xyz, tr.quat)]
        return tr

    def gaps(self) -> list[tuple[float, float]]:
        """[first, last] time of each run of frames where the object was not seen."""
        d = np.diff(np.concatenate([[0], (~self.seen).astype(int), [0]]))
        return [(float(self.t[a]), float(self.t[b - 1])) for a, b in zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1))]


def check_size(camera: Camera, size: tuple[int, int], source: str, camera_path: str | Path = "camera.yaml") -> None:
    if tuple(size) != camera.size:
        raise FormatError(source, "", None, f"frames are {size[0]}x{size[1]}, but {camera_path} gives "
                          f"image_width x image_height {camera.size[0]}x{camera.size[1]}")


def track_video(video: str | Path, camera: Camera, tags: TagSet, objects: list[str],
                params: TrackerParams = TrackerParams(), camera_path: str | Path = "camera.yaml",
                progress=None) -> dict[str, TrackedVideo]:
    """Track `objects` through every frame of a video file. `progress(k, n)` per frame."""
    import time

    from .sources import VideoFile

    src = VideoFile(video)
    check_size(camera, src.size, str(video), camera_path)
    tracker = TagTracker(camera, tags, objects, params)
    rows: dict[str, list] = {o: [] for o in objects}
    ts = []
    start, cpu = time.perf_counter(), time.process_time()
    for k, t, img in src:
        ts.append(t)
        for est in tracker.update(img, t):
            if est.seen:
                p, q = est.X_WO.translation, Rotation.from_matrix(est.X_WO.rotation).as_quat()
            else:
                p, q = np.full(3, np.nan), np.full(4, np.nan)
            rows[est.object].append((*p, *q, len(est.tags), len(est.rejected)))
        if progress is not None:
            progress(k + 1, src.frames)
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    t = np.asarray(ts)
    out = {}
    for o in objects:
        a = np.asarray(rows[o], float).reshape(-1, 9)
        out[o] = TrackedVideo(o, t, np.isfinite(a[:, 0]), a[:, :3], a[:, 3:7], a[:, 7].astype(int),
                              a[:, 8].astype(int), seconds, cpu)
    return out
