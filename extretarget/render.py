"""Headless pictures of a simulated world: PNG stills, GIF/MP4 rollouts, and a plan's picture
(like the paper's Fig. 5a: the object at x_0 and at every goal G_i, the robot at each step's
retarget_q).

PyBullet's CPU renderer (ER_TINY_RENDERER) needs no display or GPU, so videos render in DIRECT mode
on a server. The camera looks at the workspace from the front-left, above the robot's reach.
"""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pybullet as pb

from . import geometry
from .formats import Plan, Scene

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


def robot_and_object(world, height: float = 0.3, distance: float = 1.6) -> dict:
    """A camera (`frame`'s keywords) on the midpoint between the robot's base (the world origin)
    and the object as it is now, from the front-left: both in the picture, the arm's top too."""
    p = world.object_pose().translation
    return {"target": (0.5 * float(p[0]), 0.5 * float(p[1]), height), "distance": distance,
            "yaw": 60.0, "pitch": -25.0}


def check_video_path(path: str | Path) -> None:
    """ValueError (a one-line message) unless a rollout can be written to `path`: checked before the
    trial runs, not after a minute of rendering."""
    suffix = Path(path).suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"--video {path}: a rollout is written as .gif or .mp4, not {suffix or 'no suffix'!r}")
    if suffix == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise ValueError(f"--video {path}: an MP4 needs imageio's ffmpeg plugin "
                             f"(pip install 'imageio[ffmpeg]'); a .gif needs nothing more") from None


class Recorder:
    """Collects frames at `fps` of simulated time while attached to a SimBackend; `save` writes a
    GIF (or MP4 if the name ends in .mp4 and imageio's ffmpeg plugin is installed). The camera is
    fixed when recording starts: `camera` (`frame`'s keywords), by default `robot_and_object`."""

    def __init__(self, world, fps: float = 10.0, width: int = 320, height: int = 240,
                 camera: dict | None = None) -> None:
        self.fps, self.size = fps, (width, height)
        self.camera = robot_and_object(world) if camera is None else camera
        self.frames: list[np.ndarray] = []
        self._next = world.time()
        world.observers.append(self)

    def __call__(self, world) -> None:
        if world.time() + 1e-9 >= self._next:
            self.frames.append(frame(world, *self.size, **self.camera))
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


# ----------------------------------------------------------------------------------- plans
GOAL_COLOURS = [(0.2, 0.7, 0.3, 1.0), (0.95, 0.8, 0.2, 1.0), (0.3, 0.5, 0.9, 1.0), (0.7, 0.35, 0.8, 1.0),
                (0.3, 0.8, 0.8, 1.0)]


def _ghost(world, obj, X, rgba) -> int:
    """A visual-only copy of the object's bounding box (it takes no part in the physics)."""
    c = world.client
    vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(0.5 * obj.extents).tolist(), rgbaColor=rgba,
                               physicsClientId=c)
    X_WB = X * geometry.se3(obj.center_O, [0, 0, 0, 1])
    p, q = geometry.xyz_quat(X_WB)
    return pb.createMultiBody(0, -1, vis, p.tolist(), q.tolist(), physicsClientId=c)


def render_plan(plan: Plan, scene: Scene, path: str | Path, camera: dict | None = None) -> Path:
    """One overview panel (x_0 and every goal) and one panel per step (object at the step's start,
    robot at its retarget_q, the goal it is asked to reach), saved as one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .backends.sim import SimBackend

    obj = scene.object
    # a side view from the robot's right: the pivot seen in profile, the arm not in front of the object
    centre = np.mean([s.goal.xyz for s in plan.steps] + [plan.steps[0].start.xyz], axis=0)
    camera = {"target": (float(centre[0]), float(centre[1]), 0.1), "distance": 1.15, "yaw": 15.0,
              "pitch": -25.0, **(camera or {})}
    panels = []
    # PyBullet draws the Panda; an FR3 plan is drawn on it: the two arms share their kinematics
    # (every link frame equal at equal q, tests/test_robot_model.py), not their meshes or limits
    with SimBackend(scene.with_robot_model("panda")) as world:
        ghosts = [_ghost(world, obj, s.goal.X, GOAL_COLOURS[i % len(GOAL_COLOURS)])
                  for i, s in enumerate(plan.steps)]
        panels.append(("plan: x0 (red) and goals " + ", ".join(
            f"G{i + 1}" for i in range(len(plan.steps))), frame(world, 640, 480, **camera)))
        for g in ghosts:
            pb.removeBody(g, physicsClientId=world.client)
        for i, step in enumerate(plan.steps):
            q = step.robot_q
            world.reset(X_WO=step.start.X, q=None if q is None else q[:7],
                        width=0.08 if q is None else q[7])
            g = _ghost(world, obj, step.goal.X, GOAL_COLOURS[i % len(GOAL_COLOURS)])
            contact = step.contacts.robot_object
            panels.append((f"{i + 1}: {step.primitive} ({contact if contact != 'none' else 'contact chosen by π'})"
                           f" -> G{i + 1} [{', '.join(step.contacts.object_env)}]", frame(world, 640, 480, **camera)))
            pb.removeBody(g, physicsClientId=world.client)
    cols = min(3, len(panels))
    rows = int(np.ceil(len(panels) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.2 * rows), squeeze=False)
    for ax in axes.ravel():
        ax.axis("off")
    for ax, (title, img) in zip(axes.ravel(), panels):
        ax.imshow(img)
        ax.set_title(title, fontsize=9)
    fig.suptitle(f"{Path(plan.demo).name} -> {Path(plan.scene).name}" + ("" if plan.retarget_x else " (no retarget_x)")
                 + ("" if plan.robot_model == "panda" else f" ({plan.robot_model} drawn as the Panda)"), fontsize=10)
    return save_figure(fig, path)


def save_figure(fig, path: str | Path) -> Path:
    """A matplotlib figure laid out tight, written as a PNG at 90 dpi (its folder made), closed."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
