"""Headless pictures of a simulated world: PNG stills and GIF/MP4 rollouts.

PyBullet's CPU renderer (ER_TINY_RENDERER) needs no display or GPU, so videos render in DIRECT mode
on a server. The camera looks at the workspace from the front-left, above the robot's reach.
"""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pybullet as pb

WIDTH, HEIGHT = 480, 360


def frame(world, width: int = WIDTH, height: int = HEIGHT, target=(0.5, 0.0, 0.1),
          distance: float = 1.3, yaw: float = 50.0, pitch: float = -30.0) -> np.ndarray:
    """An RGB image (H, W, 3) of a `SimBackend`'s world."""
    c = world.client
    view = pb.computeViewMatrixFromYawPitchRoll(target, distance, yaw, pitch, 0.0, 2, physicsClientId=c)
    proj = pb.computeProjectionMatrixFOV(50.0, width / height, 0.05, 5.0, physicsClientId=c)
    _, _, rgba, _, _ = pb.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER,
                                         physicsClientId=c)
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]


def render_png(world, path: str | Path, **camera) -> Path:
    """Save a still image of the world as it is now."""
    path = Path(path)
    imageio.imwrite(path, frame(world, **camera))
    return path


class Recorder:
    """Collects frames at `fps` of simulated time while attached to a SimBackend; `save` writes a
    GIF (or MP4 if the name ends in .mp4 and imageio's ffmpeg plugin is installed)."""

    def __init__(self, world, fps: float = 10.0, width: int = 320, height: int = 240) -> None:
        self.fps, self.size = fps, (width, height)
        self.frames: list[np.ndarray] = []
        self._next = world.time()
        world.observers.append(self)

    def __call__(self, world) -> None:
        if world.time() + 1e-9 >= self._next:
            self.frames.append(frame(world, *self.size))
            self._next += 1.0 / self.fps

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        if not self.frames:
            raise ValueError("no frames recorded")
        if path.suffix.lower() == ".gif":
            imageio.mimsave(path, self.frames, duration=1.0 / self.fps, loop=0)
        else:
            imageio.mimsave(path, self.frames, fps=self.fps)
        return path
