"""RGB cameras rendered headless while a simulated trial runs (PyBullet's CPU renderer), and the
per-episode videos they make.

`front`: fixed, the workspace and the whole arm seen from the front-left (the same for every
episode); `wrist`: on the hand, looking along the fingers (the TCP's z axis) from beside them, as
a camera on a Franka's hand sits. Frames are rendered at the dataset's fps on the same ticks as
the frames `frames.episode_frames` takes of the trace.

The world is the trial's, built without the Panda's visual meshes (`SimBackend(visuals=False)`),
so the arm is drawn as its collision hulls: a 128x128 image then costs ~3.5 ms instead of ~16 ms
(visual meshes) or ~6 ms (with shadows).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

CAMERAS = ("front", "wrist")
CODEC, PIX_FMT, GOP, CRF = "h264", "yuv420p", 2, 30   # lerobot's encoder settings with its h264 codec
FRONT = {"target": (0.45, 0.0, 0.25), "distance": 1.7, "yaw": 50.0, "pitch": -25.0}   # orbit about target, m / deg
FRONT_FOV_DEG, WRIST_FOV_DEG = 50.0, 70.0
WRIST_EYE_E = np.array([0.07, 0.0, -0.05])            # camera in the TCP frame E, m
WRIST_LOOK_E = np.array([0.0, 0.0, 0.15])             # the point it looks at, in E


def parse_cameras(text: str | None) -> tuple[str, ...]:
    if not text:
        return ()
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    bad = [n for n in names if n not in CAMERAS]
    if bad or len(set(names)) != len(names):
        raise ValueError(f"--cameras {text!r}: a comma-separated list of {', '.join(CAMERAS)} without repeats")
    return names


def parse_size(text: str) -> tuple[int, int]:
    """WIDTHxHEIGHT, both even (the video's 4:2:0 chroma needs even sides) -> (width, height)."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
        if w < 16 or h < 16 or w % 2 or h % 2:
            raise ValueError
    except ValueError:
        raise ValueError(f"--image-size {text!r}: WIDTHxHEIGHT, even numbers of at least 16, e.g. 128x128") from None
    return w, h


def front_frame(world, width: int, height: int) -> np.ndarray:
    import pybullet as pb

    view = pb.computeViewMatrixFromYawPitchRoll(FRONT["target"], FRONT["distance"], FRONT["yaw"],
                                                FRONT["pitch"], 0.0, 2, physicsClientId=world.client)
    return _image(world, view, width, height, FRONT_FOV_DEG)


def wrist_frame(world, width: int, height: int) -> np.ndarray:
    import pybullet as pb

    X = world.robot_state().X_WE
    eye, look = X.act(WRIST_EYE_E), X.act(WRIST_LOOK_E)
    view = pb.computeViewMatrix(eye.tolist(), look.tolist(), (-X.rotation[:, 0]).tolist(),
                                physicsClientId=world.client)
    return _image(world, view, width, height, WRIST_FOV_DEG)


def _image(world, view, width: int, height: int, fov_deg: float) -> np.ndarray:
    """RGB (h, w, 3) from PyBullet's CPU renderer, without shadows or a segmentation mask (shadows
    doubled the cost of a 128x128 image, 3.5 -> 7.5 ms)."""
    import pybullet as pb

    c = world.client
    proj = pb.computeProjectionMatrixFOV(fov_deg, width / height, 0.01, 5.0, physicsClientId=c)
    _, _, rgba, _, _ = pb.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER, shadow=0,
                                         flags=pb.ER_NO_SEGMENTATION_MASK, physicsClientId=c)
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]


class Cameras:
    """Renders `names` at `fps` of simulated time while attached to a SimBackend (`attach`)."""

    def __init__(self, names, fps: int, size: tuple[int, int]):
        self.names, self.fps, self.size = tuple(names), fps, size
        self.frames: dict[str, list[np.ndarray]] = {n: [] for n in self.names}
        self._next = 0

    def attach(self, world) -> None:
        self._render(world)           # the frame at t = 0: the trace's first row
        world.observers.append(self)

    def __call__(self, world) -> None:
        if world.time() * self.fps + 1e-6 >= self._next:
            self._render(world)

    def _render(self, world) -> None:
        w, h = self.size
        for n in self.names:
            self.frames[n].append(front_frame(world, w, h) if n == "front" else wrist_frame(world, w, h))
        self._next += 1

    def save(self, directory: Path, n_frames: int) -> dict[str, dict]:
        """Each camera's first `n_frames` frames as DIRECTORY/<name>.mp4; their image stats."""
        stats = {}
        for n in self.names:
            frames = self.frames[n][:n_frames]
            if len(frames) != n_frames:
                raise RuntimeError(f"camera {n}: {len(frames)} frames rendered for {n_frames} dataset frames")
            encode_video(frames, directory / f"{n}.mp4", self.fps)
            stats[n] = image_stats(np.stack(frames))
        return stats


def encode_video(frames: list[np.ndarray], path: Path, fps: int) -> None:
    from ..extras import import_extra

    av = import_extra("av", "dataset", "writing videos")
    h, w = frames[0].shape[:2]
    with av.open(str(path), "w") as out:
        # lerobot's g and crf; preset veryfast: half libx264's default (medium) encoding time at 128x128
        stream = out.add_stream(CODEC, fps, options={"g": str(GOP), "crf": str(CRF), "preset": "veryfast"})
        stream.pix_fmt, stream.width, stream.height = PIX_FMT, w, h
        for img in frames:
            for packet in stream.encode(av.VideoFrame.from_ndarray(img, format="rgb24")):
                out.mux(packet)
        for packet in stream.encode():
            out.mux(packet)


QUANTILES = (0.01, 0.10, 0.50, 0.90, 0.99)


def feature_stats(x: np.ndarray) -> dict[str, list]:
    """LeRobot's per-feature statistics over axis 0: min, max, mean, std, count, q01..q99."""
    x = np.asarray(x, dtype=np.float64)
    if x.ndim == 1:
        x = x[:, None]
    stats = {"min": x.min(0), "max": x.max(0), "mean": x.mean(0), "std": x.std(0),
             "count": np.array([len(x)])}
    for q, v in zip(QUANTILES, np.quantile(x, QUANTILES, axis=0)):
        stats[f"q{int(q * 100):02d}"] = v
    return {k: np.asarray(v).tolist() for k, v in stats.items()}


def image_stats(frames: np.ndarray, samples: int = 20) -> dict[str, list]:
    """Per-channel statistics of (n, h, w, 3) uint8 frames in [0, 1], shaped (3, 1, 1) as
    LeRobot's, over `samples` frames spread over the episode (LeRobot samples frames too: the
    quantiles of every pixel would cost more than the rendering); count: the episode's frames."""
    picked = frames[np.unique(np.linspace(0, len(frames) - 1, samples).round().astype(int))]
    s = feature_stats(picked.reshape(-1, 3) / 255.0)
    s = {k: [[[c]] for c in v] for k, v in s.items()}
    s["count"] = [len(frames)]
    return s
