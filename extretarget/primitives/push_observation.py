"""The push policy's observation (`Observer`) and the planar geometry it is built from: the one
interface between a learned push policy and the world, the same code in training (`learn/env.py`)
and on the Panda (`push_learned.py`). The shipped policies' input layouts are fixed by these names."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from ..formats import ObjectSpec, Wall
from ..hardware import FINGER_HALF_THICKNESS, HAND_UNDERSIDE_ABOVE_TCP, TRAINING_REACH

CONTROL_HZ = 10.0
CONTROL_DT = 1.0 / CONTROL_HZ
MAX_SPEED = 0.15                     # m/s of the fingertip at |action| = 1
FINGER_RADIUS = FINGER_HALF_THICKNESS    # the closed Panda fingers' thin side: the trained fingertip's radius
HAND_CLEARANCE = HAND_UNDERSIDE_ABOVE_TCP
REACH = TRAINING_REACH               # m from the Panda's base axis: farther out the elbow hits its limit
WALL_RANGE = 0.4                     # m; a wall farther from the goal is reported as absent
OBS_DIM, ACT_DIM = 21, 2

OBS_NAMES = ("box_x_G", "box_y_G", "sin_dyaw", "cos_dyaw", "tip_x_G", "tip_y_G", "tip_x_O", "tip_y_O",
             "box_vx_G", "box_vy_G", "box_wz", "half_x", "half_y", "tip_surface_dist",
             "wall_near", "wall_dist_G", "wall_nx_G", "wall_ny_G", "prev_ax", "prev_ay", "box_dist")
HAND_OBS_NAMES = ("hand_sin2yaw_G", "hand_cos2yaw_G")
#: The arm's reach (the effector cannot move out past it): the goal's and the fingertip's margin
#: inside it (m) and the outward direction at the goal in the goal frame. Without them a policy
#: cannot tell a goal whose far side is out of reach from one it can go round.
REACH_OBS_NAMES = ("reach_goal_margin", "reach_tip_margin", "reach_nx_G", "reach_ny_G")
#: The obstacle nearest the object (within OBSTACLE_RANGE): its centre, yaw (doubled: a box is
#: symmetric under a half turn) and half size in the goal frame, and its distance to the fingertip.
OBSTACLE_OBS_NAMES = ("obst_near", "obst_x_G", "obst_y_G", "obst_sin2yaw_G", "obst_cos2yaw_G", "obst_half_x",
                      "obst_half_y", "tip_obst_dist")
OBSTACLE_RANGE = 0.3                 # m from the object's centre; a farther obstacle is reported as absent


def obs_names(effector: str, obstacles: bool = False, reach: bool = False) -> tuple[str, ...]:
    return OBS_NAMES + (HAND_OBS_NAMES if effector in ("hand", "panda") else ()) + \
        (REACH_OBS_NAMES if reach else ()) + (OBSTACLE_OBS_NAMES if obstacles else ())


def obs_dim(effector: str, obstacles: bool = False, reach: bool = False) -> int:
    return len(obs_names(effector, obstacles, reach))


def obs_layout(dim: int) -> tuple[bool, bool, bool]:
    """(sees the hand's yaw, sees obstacles, sees the arm's reach) of a policy with `dim` inputs."""
    for hand in (False, True):
        for obstacles in (False, True):
            for reach in (False, True):
                if obs_dim("hand" if hand else "fingertip", obstacles, reach) == dim:
                    return hand, obstacles, reach
    raise ValueError(f"a push policy with {dim} inputs matches no observation layout")



def planar(X: pin.SE3) -> tuple[np.ndarray, float]:
    """(xy, yaw) of a pose whose z axis is (about) vertical."""
    R = X.rotation
    return X.translation[:2].copy(), math.atan2(R[1, 0], R[0, 0])


def wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def rot2(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def tip_height(obj: ObjectSpec) -> float:
    """Fingertip (TCP) height while pushing: mid-height of the object, at least 2 cm."""
    return max(0.5 * float(obj.extents[2]), 0.02)


def within_reach(v_W: np.ndarray, p_xy: np.ndarray, reach: float = REACH) -> np.ndarray:
    """The planar velocity v_W at p_xy with its outward part faded out over the last 2 cm before
    `reach`: the arm's workspace (the robot's base is the world origin)."""
    r = float(np.linalg.norm(p_xy))
    out = float(v_W @ p_xy) / max(r, 1e-9)
    if out <= 0.0:
        return v_W
    return v_W - out * min(max((r - reach) / 0.02 + 1.0, 0.0), 1.0) * p_xy / max(r, 1e-9)


def surface_distance(p_O: np.ndarray, half: np.ndarray) -> float:
    """Signed distance of a point (box frame, 2-D) to the box's rectangle outline."""
    q = np.abs(p_O) - half
    return float(np.linalg.norm(np.maximum(q, 0.0)) + min(max(q[0], q[1]), 0.0))


# ----------------------------------------------------------------------------------- observation
class Observer:
    """The policy's observation from an observed object pose and the fingertip position (world).
    The same code runs in training and on the Panda (`push_learned.py`)."""

    def __init__(self, X_WG: pin.SE3, obj: ObjectSpec, wall: Wall | None, dt: float = CONTROL_DT,
                 hand_yaw: float | None = None, obstacles=None, reach: float | None = None):
        # The obstacles' inputs (None: a policy without them): centre, yaw, its rotation and half size.
        self.obstacles = None if obstacles is None else [
            (np.asarray(ob.xy, dtype=float), math.radians(ob.yaw_deg), rot2(math.radians(ob.yaw_deg)),
             0.5 * np.asarray(ob.size[:2], dtype=float)) for ob in obstacles]
        self.half = 0.5 * np.asarray(obj.extents[:2], dtype=float)
        self.dt = dt
        self._wall_W, self._hand_yaw, self._reach = wall, hand_yaw, reach
        self._set_goal(X_WG)
        self.prev = None

    def _set_goal(self, X_WG: pin.SE3) -> None:
        self.p_g, self.yaw_g = planar(X_WG)
        # The hand effector's extra inputs; a fingertip (None) has no orientation.
        h = self._hand_yaw
        self.hand = () if h is None else (math.sin(2.0 * (h - self.yaw_g)), math.cos(2.0 * (h - self.yaw_g)))
        self.R_g = rot2(self.yaw_g)
        if self._reach is not None:     # (a policy that sees the reach; the robot's base is the origin)
            r = max(float(np.linalg.norm(self.p_g)), 1e-9)
            self.reach_goal = (self._reach - r, *(self.R_g.T @ (self.p_g / r)))
        wall = self._wall_W
        if wall is None:
            self.wall = np.array([0.0, WALL_RANGE, 0.0, 0.0])
        else:
            n = wall.normal_W[:2]
            dist = float((self.p_g - wall.p_WF[:2]) @ n)
            near = dist < WALL_RANGE
            self.wall = np.array([float(near), min(dist, WALL_RANGE), *(self.R_g.T @ n if near else (0.0, 0.0))])

    def retarget(self, X_WG: pin.SE3) -> None:
        """A new goal within an episode (the learned push's sub-goals on the arm); the velocity
        history is carried over into the new goal's frame."""
        prev = None
        if self.prev is not None:
            e, dyaw = self.prev
            prev = (self.p_g + self.R_g @ e, self.yaw_g + dyaw)
        self._set_goal(X_WG)
        if prev is not None:
            self.prev = (self.R_g.T @ (prev[0] - self.p_g), wrap(prev[1] - self.yaw_g))

    def errors(self, X_WO: pin.SE3) -> tuple[np.ndarray, float]:
        """Object position (goal frame, 2-D) and yaw error."""
        p, yaw = planar(X_WO)
        return self.R_g.T @ (p - self.p_g), wrap(yaw - self.yaw_g)

    def __call__(self, X_WO: pin.SE3, p_tip_W: np.ndarray, prev_action: np.ndarray) -> np.ndarray:
        e, dyaw = self.errors(X_WO)
        p, yaw = planar(X_WO)
        tip_O = rot2(yaw).T @ (p_tip_W - p)
        if self.prev is None:
            vel = np.zeros(3)
        else:
            vel = np.array([*(e - self.prev[0]), wrap(dyaw - self.prev[1])]) / self.dt
        self.prev = (e, dyaw)
        return np.concatenate([e, (math.sin(dyaw), math.cos(dyaw)), self.R_g.T @ (p_tip_W - self.p_g), tip_O,
                               vel, self.half, (surface_distance(tip_O, self.half) - FINGER_RADIUS,),
                               self.wall, prev_action, (np.linalg.norm(e),), self.hand,
                               self._reach_inputs(p_tip_W), self._obstacle(p, p_tip_W)]).astype(np.float32)

    def _reach_inputs(self, p_tip_W: np.ndarray) -> tuple[float, ...]:
        if self._reach is None:
            return ()
        margin, nx, ny = self.reach_goal
        return (margin, self._reach - float(np.linalg.norm(p_tip_W)), nx, ny)

    def _obstacle(self, p_obj_W: np.ndarray, p_tip_W: np.ndarray) -> tuple[float, ...]:
        if self.obstacles is None:
            return ()
        best, near = None, OBSTACLE_RANGE
        for ob in self.obstacles:
            c, _, R, half = ob
            d = surface_distance(R.T @ (p_obj_W - c), half)
            if d < near:
                best, near = ob, d
        if best is None:
            return (0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, OBSTACLE_RANGE)
        c, yaw, R, half = best
        tip = surface_distance(R.T @ (p_tip_W - c), half) - FINGER_RADIUS
        a = 2.0 * (yaw - self.yaw_g)
        return (1.0, *(self.R_g.T @ (c - self.p_g)), math.sin(a), math.cos(a), *half, min(tip, OBSTACLE_RANGE))
