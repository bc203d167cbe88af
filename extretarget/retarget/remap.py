"""remap_x (paper Sec. IV-C): the demo's relative motions between switch poses, applied to the test
object's initial pose.

The authors apply the demo's world-frame displacement and rotation increment of each primitive to the
test object. We express them in the wall frame instead, so that a test wall at another yaw turns the
demonstrated motion with it (a push "toward the wall" stays toward the wall); without a wall in
both scenes the wall frame is the world frame and this is the authors' remap exactly.
"""

from __future__ import annotations

import pinocchio as pin

from ..formats import Demo, Scene


def wall_frame(scene: Scene) -> pin.SE3:
    """X_WF: the frame of the wall's bottom edge centre (identity without a wall)."""
    if scene.wall is None:
        return pin.SE3.Identity()
    return pin.SE3(pin.utils.rotate("z", scene.wall.yaw), scene.wall.p_WF)


def remap_x(demo: Demo, scene: Scene) -> list[pin.SE3]:
    """x̃_0 .. x̃_N: the test object's initial pose followed by the remapped switch poses."""
    demo_poses = [p.X for p in demo.switch_poses()]
    X_WFd = wall_frame(demo.scene_model) if scene.wall is not None else pin.SE3.Identity()
    X_WFt = wall_frame(scene) if demo.scene_model.wall is not None else pin.SE3.Identity()
    R_td = X_WFt.rotation @ X_WFd.rotation.T       # demo wall orientation -> test wall orientation
    out = [scene.initial_pose.X]
    for X_a, X_b in zip(demo_poses[:-1], demo_poses[1:]):
        dp_W = X_b.translation - X_a.translation
        dR_W = X_b.rotation @ X_a.rotation.T
        prev = out[-1]
        out.append(pin.SE3(R_td @ dR_W @ R_td.T @ prev.rotation, prev.translation + R_td @ dp_W))
    return out
