"""A picture of a plan (like the paper's Fig. 5a): the scene, the object at x_0 and at every goal G_i,
and the robot at each step's retarget_q, rendered headless with PyBullet's CPU renderer."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pybullet as pb  # noqa: E402

from .. import geometry  # noqa: E402
from ..formats import Plan, Scene  # noqa: E402
from ..render import frame  # noqa: E402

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
    from ..backends.sim import SimBackend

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
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
