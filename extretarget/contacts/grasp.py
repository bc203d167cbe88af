"""σ^q `grasp`: the open hand placed so that closing it grasps the object top-down.

Paper Sec. IV-B: "the end effector is placed such that closing the gripper results in a top-down
object grasp". The configuration is AT grasp depth (use `RobotIK.approach` for the pre-grasp
waypoint above it):

- the closing axis (hand y) horizontal and across the SHORT horizontal extent of the object's
  bounding box (the hand's yaw may be either way round);
- the fingers pointing down, tilted at most TILT about the closing axis (a tilt about that axis
  leaves the grasp top-down across the same two faces; like the authors' 0.2 rad orientation
  tolerance it lets the arm reach objects near the edge of its workspace);
- the pad midpoint above the top-face centre (the centre of the 4 highest vertices) in xy and
  between DEPTH_MIN and DEPTH_MAX below it (at most half the object's height; the warm start aims
  at DEPTH);
- the width = short extent + MARGIN (MARGIN / 2 clearance on each side). An object whose short
  extent needs more than the hand's 0.08 m opening is infeasible (`infeasible` says why).
"""

from __future__ import annotations

import numpy as np

from ..robot import WIDTH_MAX, hand_rotation, tcp_pose_for_pads
from .top import top_face_center

DEPTH = 0.02
DEPTH_MIN = 0.01
DEPTH_MAX = 0.03
MARGIN = 0.01
TILT = np.deg2rad(15.0)
_Z = np.array([0.0, 0.0, 1.0])


class Grasp:
    name = "grasp"
    flippable = True

    def __init__(self, world):
        self.robot = world.robot
        R_WO = world.X_WO.rotation
        up = int(np.argmax(np.abs(R_WO[2])))          # object axis closest to vertical
        horiz = [i for i in range(3) if i != up]
        ext = world.extents_O
        short, long_ = sorted(horiz, key=lambda i: ext[i])
        self.short_extent = float(ext[short])
        self.u = self._horizontal(R_WO[:, short])      # closing direction
        self.l = self._horizontal(R_WO[:, long_])      # along the long extent
        corners = world.object_corners_W()
        self.top = top_face_center(corners)
        half = 0.5 * (self.top[2] - corners[:, 2].min())
        self.depth = (min(DEPTH_MIN, half), min(DEPTH, half), min(DEPTH_MAX, half))
        self._cos_tilt = np.cos(TILT)
        self.width = self.short_extent + MARGIN
        self.infeasible = (None if self.width <= WIDTH_MAX else
                           f"short horizontal extent {self.short_extent * 1e3:.0f} mm + "
                           f"{MARGIN * 1e3:.0f} mm margin exceeds the hand's "
                           f"{WIDTH_MAX * 1e3:.0f} mm opening")

    @staticmethod
    def _horizontal(v):
        v = np.array([v[0], v[1], 0.0])
        return v / np.linalg.norm(v)

    def target(self, flip: bool = False):
        # hand x ⟂ closing axis; pick the yaw whose front faces away from the robot base
        front = np.cross(self.u, -_Z)
        if front[0] < 0:
            front = -front
        R = hand_rotation(-front if flip else front, -_Z)
        return tcp_pose_for_pads(self.robot, R, self.top - self.depth[1] * _Z), min(self.width, WIDTH_MAX)

    def eq(self, world):
        h = world.robot.hand
        m, Jm = world.pad_midpoint()
        yz, g_yz = world.axis_dot(h, 1, _Z)
        yl, g_yl = world.axis_dot(h, 1, self.l)
        g_w = np.zeros(8)
        g_w[7] = 1.0
        return (np.array([m[0] - self.top[0], m[1] - self.top[1], yz, yl,
                          world.x[7] - self.width]),
                np.vstack([Jm[:2], g_yz, g_yl, g_w]))

    def ineq(self, world):
        m, Jm = world.pad_midpoint()
        below = self.top[2] - m[2]
        down, g_down = world.axis_dot(world.robot.hand, 2, -_Z)
        return (np.array([below - self.depth[0], self.depth[2] - below, down - self._cos_tilt]),
                np.vstack([-Jm[2], Jm[2], g_down]))

    def report(self, world) -> dict[str, float]:
        R = world.rotation(world.robot.hand)
        m, _ = world.pad_midpoint()
        below = self.top[2] - m[2]
        depth = max(0.0, self.depth[0] - below, below - self.depth[2])
        tilt = np.arccos(np.clip(-R[2, 2], -1.0, 1.0)) - TILT
        across = np.arcsin(np.clip(max(abs(R[:, 1] @ self.l), abs(R[:, 1] @ _Z)), 0.0, 1.0))
        return {"grasp_mm": 1e3 * max(float(np.linalg.norm(m[:2] - self.top[:2])), depth,
                                      abs(world.x[7] - self.width)),
                "grasp_deg": float(np.degrees(max(tilt, across, 0.0)))}
