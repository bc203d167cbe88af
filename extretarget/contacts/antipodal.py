"""σ^q `antipodal`: the fingertips press the object's side opposite the wall-object contact.

Paper Sec. IV-B: the fingertip-object distances are zero and the fingertips lie inside the cone of
half-angle π/6 about the wall normal (pointing toward the robot, `formats.Wall.normal_W`) with apex
at the object's bounding-box centre. As in the authors' implementation (official-code notes §4.2),
also:

- the fingers point down within π/6 of world -z;
- the object's centre is in front of the hand (the front half-space of the hand's +x axis);
- both pad points below the top of the bounding box, so a finger presses the side face and does not
  rest on the top face near its edge (which the cone alone allows for flat objects).

The gripper width is free. The geometric target (the warm start) puts the hand front toward the
wall, the pad midpoint level with the object centre on its robot-facing side, and the fingers
tilted TILT toward the wall so that the tapered finger front meets the face with its tip and the
hand body stays clear of the top face.
"""

from __future__ import annotations

import numpy as np

from ..hardware import FINGER_HULL_HALF_THICKNESS
from ..robot import hand_rotation, tcp_pose_for_pads

CONE_ANGLE = np.pi / 6
DOWN_ANGLE = np.pi / 6
TILT = np.deg2rad(10.0)
_Z = np.array([0.0, 0.0, 1.0])


class Antipodal:
    name = "antipodal"
    flippable = False     # the hand must face the object

    def __init__(self, world, wall_normal_W: np.ndarray):
        self.robot = world.robot
        self.n = np.asarray(wall_normal_W, dtype=float)
        corners = world.object_corners_W()
        self.c = world.object_center_W()
        self.z_top = float(corners[:, 2].max())
        self.reach = float(np.max((corners - self.c) @ self.n))   # support of the box along n
        self.contact_pairs = (world.left_finger_pair, world.right_finger_pair)
        self._cos_cone, self._cos_down = np.cos(CONE_ANGLE), np.cos(DOWN_ANGLE)

    def target(self, flip: bool = False):
        z_H = -np.cos(TILT) * _Z - np.sin(TILT) * self.n
        R = hand_rotation(-self.n, z_H)
        p = self.c + (self.reach + FINGER_HULL_HALF_THICKNESS + 0.002) * self.n
        return tcp_pose_for_pads(self.robot, R, p), 0.0

    def _cone(self, world, frame):
        """cos-form cone residual (p - c)·n - cos α |p - c| >= 0 and its gradient."""
        r = world.position(frame) - self.c
        nr = np.linalg.norm(r)
        g = (self.n - self._cos_cone * r / nr) @ world.frame_jacobian(frame)[:3]
        return r @ self.n - self._cos_cone * nr, g

    def eq(self, world):
        k = list(self.contact_pairs)
        return world.distances[k], np.vstack([world.distance_gradient(i) for i in k])

    def ineq(self, world):
        p = world.robot
        cone_l, g_l = self._cone(world, p.left_pad)
        cone_r, g_r = self._cone(world, p.right_pad)
        down, g_down = world.axis_dot(p.hand, 2, -_Z)
        # object centre in front of the hand: (c - p_tcp)·x_H >= 0
        p_t = world.position(p.tcp)
        front, g_front_rot = world.axis_dot(p.tcp, 0, self.c - p_t)
        g_front = g_front_rot - world.rotation(p.tcp)[:, 0] @ world.frame_jacobian(p.tcp)[:3]
        below_l = self.z_top - world.position(p.left_pad)[2]
        below_r = self.z_top - world.position(p.right_pad)[2]
        return (np.array([cone_l, cone_r, down - self._cos_down, front, below_l, below_r]),
                np.vstack([g_l, g_r, g_down, g_front,
                           -world.frame_jacobian(p.left_pad)[2],
                           -world.frame_jacobian(p.right_pad)[2]]))

    def report(self, world) -> dict[str, float]:
        p = world.robot
        d = world.distances[list(self.contact_pairs)]
        cone = 0.0
        for frame in (p.left_pad, p.right_pad):
            r = world.position(frame) - self.c
            angle = np.arccos(np.clip(r @ self.n / np.linalg.norm(r), -1.0, 1.0))
            cone = max(cone, angle - CONE_ANGLE)
        down = np.arccos(np.clip(-world.rotation(p.hand)[2, 2], -1.0, 1.0)) - DOWN_ANGLE
        front = -(self.c - world.position(p.tcp)) @ world.rotation(p.tcp)[:, 0]
        above = max(world.position(p.left_pad)[2], world.position(p.right_pad)[2]) - self.z_top
        return {"antipodal_mm": 1e3 * max(float(np.abs(d).max()), front, above, 0.0),
                "antipodal_deg": float(np.degrees(max(cone, down, 0.0)))}
