"""remap_x (paper Sec. IV-C): the demo's relative motions between switch poses, applied to the test
object.

The authors apply the demo's world-frame displacement and rotation increment of each primitive to the
test object. We express them in the wall frame instead, so that a test wall at another yaw turns the
demonstrated motion with it (a push "toward the wall" stays toward the wall); without a wall in
both scenes the wall frame is the world frame and this is the authors' remap exactly.

Algorithm 1 chains every x̃ from x_0 alone (`remap_x`). The plan instead applies primitive i's
motion to where primitive i is retargeted to start (`apply_motion` on G_{i-1}): with a wall at
another distance, a pull of 8 cm away from the wall then still ends 8 cm from the wall rather than
wherever the x_0 chain puts it. With `--no-retarget-x` both are the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..formats import Demo, Scene


@dataclass(frozen=True)
class Motion:
    """One primitive's demonstrated motion, expressed in the test scene's world frame."""

    dp_W: np.ndarray      # displacement of the object origin
    dR_W: np.ndarray      # rotation increment (world frame, pre-multiplied)


def wall_frame(scene: Scene) -> pin.SE3:
    """X_WF: the frame of the wall's bottom edge centre (identity without a wall)."""
    if scene.wall is None:
        return pin.SE3.Identity()
    return pin.SE3(pin.utils.rotate("z", scene.wall.yaw), scene.wall.p_WF)


def demo_motions(demo: Demo, scene: Scene) -> list[Motion]:
    """Each primitive's motion in the demo, turned from the demo wall's frame into the test wall's."""
    both_walls = scene.wall is not None and demo.scene_model.wall is not None
    R_td = (wall_frame(scene).rotation @ wall_frame(demo.scene_model).rotation.T if both_walls
            else np.eye(3))
    poses = [p.X for p in demo.switch_poses()]
    return [Motion(R_td @ (b.translation - a.translation), R_td @ (b.rotation @ a.rotation.T) @ R_td.T)
            for a, b in zip(poses[:-1], poses[1:])]


def apply_motion(X_start: pin.SE3, motion: Motion) -> pin.SE3:
    return pin.SE3(motion.dR_W @ X_start.rotation, X_start.translation + motion.dp_W)


def remap_x(demo: Demo, scene: Scene) -> list[pin.SE3]:
    """Algorithm 1's x̃_0 .. x̃_N: the test object's initial pose followed by the chained motions."""
    out = [scene.initial_pose.X]
    for m in demo_motions(demo, scene):
        out.append(apply_motion(out[-1], m))
    return out
