"""σ^q `top`: the closed fingertips just above the centre of the object's top face, pointing down.

Paper Sec. IV-B: the contact point is the geometric centre of the 4 highest bounding-box vertices;
the end effector comes down along world -z until contact. The pull primitive closes that last gap
itself (it descends until it feels the object), so the requirement leaves a small standoff:

- the gripper closed (width 0), the pad midpoint's xy at the top-face centre;
- each finger's distance to the object within [0, STANDOFF_MAX] (target STANDOFF, 5 mm);
- the fingers pointing down within DOWN_ANGLE of world -z.
"""

from __future__ import annotations

import numpy as np

from ..robot import FINGERTIP_Z_F, PAD_Z_F, hand_rotation, tcp_pose_for_pads

STANDOFF = 0.005
STANDOFF_MAX = 0.010
DOWN_ANGLE = np.pi / 6
_Z = np.array([0.0, 0.0, 1.0])


def top_face_center(corners_W: np.ndarray) -> np.ndarray:
    """Geometric centre of the 4 highest bounding-box vertices."""
    return corners_W[np.argsort(corners_W[:, 2])[-4:]].mean(axis=0)


class Top:
    name = "top"
    flippable = True      # the hand may face either way about the vertical

    def __init__(self, world):
        self.robot = world.robot
        self.c = top_face_center(world.object_corners_W())
        self.contact_pairs = (world.left_finger_pair, world.right_finger_pair)
        self._cos = np.cos(DOWN_ANGLE)
        self._pad_to_tip = FINGERTIP_Z_F - PAD_Z_F

    def target(self, flip: bool = False):
        """(TCP pose, width) that satisfies the requirement: hand front along world +x (or -x)."""
        front = np.array([-1.0 if flip else 1.0, 0.0, 0.0])
        R = hand_rotation(front, -_Z)
        return tcp_pose_for_pads(self.robot, R, self.c + (STANDOFF + self._pad_to_tip) * _Z), 0.0

    def eq(self, world):
        m, Jm = world.pad_midpoint()
        J = np.zeros((3, 8))
        J[:2] = Jm[:2]
        J[2, 7] = 1.0
        return np.array([m[0] - self.c[0], m[1] - self.c[1], world.x[7]]), J

    def ineq(self, world):
        k = list(self.contact_pairs)
        d = world.distances[k]
        G = np.vstack([world.distance_gradient(i) for i in k])
        down, g_down = world.axis_dot(world.robot.hand, 2, -_Z)
        return (np.concatenate([d, STANDOFF_MAX - d, (down - self._cos,)]),
                np.vstack([G, -G, g_down]))

    def report(self, world) -> dict[str, float]:
        m, _ = world.pad_midpoint()
        d = world.distances[list(self.contact_pairs)]
        band = max(0.0, -d.min(), d.max() - STANDOFF_MAX)
        down = np.arccos(np.clip(-world.rotation(world.robot.hand)[2, 2], -1.0, 1.0))
        return {"top_mm": 1e3 * max(float(np.linalg.norm(m[:2] - self.c[:2])), band, world.x[7]),
                "top_deg": float(np.degrees(max(0.0, down - DOWN_ANGLE)))}
