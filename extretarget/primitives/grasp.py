"""grasp: Top-down grasp across the short horizontal extent.

Controller (designed, closed loop on the observed object pose, Cartesian impedance): from the
observed pose it finds the object's horizontal axes and closes across the shorter one, hand
pointing down, fingertips `depth` below the top face (kept above the wall top when the object
stands against the wall, so the wall-side finger passes over the wall). It opens, hovers, descends
while re-centring on the observed top face (slowly past a fixture's top, stopping where a finger
rests on one), closes with a set force, and lifts. Success is
verified, never assumed: the fingers must stop on the object (width close to the object's extent,
not closed on air) and the object must rise with the hand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .. import geometry
from ..hardware import GRIP_FORCE
from .base import (MAX_WIDTH, Primitive, Task, descend, gripper_to, hand_down, hold, nearest_hand_yaw,
                   observe_mean, retreat, servo)
from .hand_clearance import HandClearance
from .policy import Coroutine, CoroutinePolicy, Outcome

#: Fingertip below the TCP (`panda_grasptarget`), m: the pads end ~1.2 cm lower.
TIP_BELOW_TCP = 0.012
#: Finger hull (pybullet_data finger.obj): 1.43 cm thick outward over its lowest 3.4 cm, 2.64 cm
#: above that.
FINGER_TIP_THICK, FINGER_BASE_THICK, FINGER_TIP_LEN = 0.0143, 0.0264, 0.034
#: Opening beyond the object's extent when the hand comes down around it, m.
OPEN_MARGIN = 0.012


@dataclass(frozen=True)
class GraspPose:
    X_WE: pin.SE3           # TCP at the grasp
    extent: float           # object extent across the fingers, m
    top_z: float
    open_width: float       # opening on the way down, m


def grasp_pose(X_WO: pin.SE3, obj, wall, R_now: np.ndarray, depth: float = 0.035,
               clear: HandClearance | None = None, clearance: float = 0.0) -> GraspPose:
    """The top-down grasp of the object at X_WO (raises PrimitiveFailed-worthy ValueError). Given
    the scene's `clear` (the hand body's hulls), the hand stays `clearance` m off every fixture,
    higher on the object where it must: the finger rule below spares the fingers, not the hand
    body, which reaches out over a wall beside the object."""
    R = X_WO.rotation
    ext = np.asarray(obj.extents, dtype=float)
    corners = geometry.transform_points(X_WO, obj.corners_O)
    top = float(corners[:, 2].max())
    centre = X_WO.act(np.asarray(obj.center_O, dtype=float))
    horizontal = [i for i in range(3) if abs(R[2, i]) < 0.5]
    if len(horizontal) < 2:
        raise ValueError("grasp: object is not resting on a face (contact requirement 'ground')")
    i = min(horizontal, key=lambda k: ext[k])
    if ext[i] > MAX_WIDTH - 0.006:
        raise ValueError(f"grasp: shortest horizontal extent {ext[i] * 100:.1f} cm does not fit the "
                         f"{MAX_WIDTH * 100:.0f} cm opening (contact requirement 'grasp')")
    closing = R[:, i].copy()
    closing[2] = 0.0
    closing /= np.linalg.norm(closing)
    x_axis = np.cross(closing, [0.0, 0.0, -1.0])
    z = top - depth
    width = min(MAX_WIDTH, float(ext[i]) + OPEN_MARGIN)
    if wall is not None:
        # The wall-side finger either fits between object and wall, or must stay above the wall.
        gap = float((centre[:2] - wall.p_WF[:2]) @ wall.normal_W[:2]) - 0.5 * width - 0.002
        if gap < FINGER_TIP_THICK:
            z = max(z, wall.height + 0.012 + TIP_BELOW_TCP)
        elif gap < FINGER_BASE_THICK:
            z = max(z, wall.height - FINGER_TIP_LEN + 0.004 + TIP_BELOW_TCP)
    z = max(z, TIP_BELOW_TCP + 0.005)
    R_WE = nearest_hand_yaw(hand_down(x_axis), R_now)
    if clear is not None:
        # the least height clear by `clearance` (the hand clears more the higher it is)
        zs = np.arange(z, top - 0.012 + 1e-9, 0.002)
        z = next((float(h) for h in zs if clear.distance(pin.SE3(R_WE, np.array([centre[0], centre[1], h])))
                  >= clearance), top)
    if z > top - 0.012:
        where = ("the wall and obstacles for the hand body" if clear is not None and clear.fixtures else
                 "the wall for the wall-side finger" if wall is not None else "the ground")
        raise ValueError(f"grasp: the object's top ({top * 100:.1f} cm) does not stand clear above "
                         f"{where} (contact requirement 'grasp')")
    return GraspPose(pin.SE3(R_WE, np.array([centre[0], centre[1], z])), float(ext[i]), top, width)


@dataclass
class GraspPolicy(CoroutinePolicy):
    depth: float = 0.035            # fingertips this far below the top face
    force: float = GRIP_FORCE       # N per finger
    lift: float = 0.10              # m
    lift_speed: float = 0.05        # m/s
    min_lift: float = 0.08          # the object must rise at least this much
    # m the open hand keeps from the believed wall and obstacles at the grasp: a hand body 0.7 mm
    # over the believed wall top was pressed on the true one (4 mm nearer) at 57 N
    clearance: float = 0.006

    def run(self, io, task: Task) -> Coroutine:
        obj, wall = task.scene.object, task.scene.wall
        X_WO = yield from observe_mean(io)
        try:
            g = grasp_pose(X_WO, obj, wall, io.robot_state().X_WE.rotation, self.depth)
            # the hand body's hulls: the finger rule above has the fingers' real stepped shape
            clear = HandClearance(task.scene, width=g.open_width, links=("hand",))
            # the open hand and fingers, for the descent past a fixture's top
            passing = HandClearance(task.scene, width=g.open_width)
            g = grasp_pose(X_WO, obj, wall, g.X_WE.rotation, self.depth, clear, self.clearance)
        except ValueError as e:
            return Outcome(False, str(e))
        yield from gripper_to(io, g.open_width)
        above = pin.SE3(g.X_WE.rotation, g.X_WE.translation + np.array([0.0, 0.0, 0.08]))
        if not (yield from servo(io, above, tol=0.01, speed=0.3, q_null=task.posture)):
            return Outcome(False, "grasp: could not reach above the object")
        # Descend, re-centring on the observed top face (closed loop on x).
        for z_off in (0.04, 0.0):
            X_WO = yield from observe_mean(io)
            try:
                g = grasp_pose(X_WO, obj, wall, g.X_WE.rotation, self.depth, clear, self.clearance)
            except ValueError as e:
                return Outcome(False, str(e))
            # Slowly past a wall or obstacle top, and no further where a finger rests on it: a wall
            # 2 cm nearer than believed took an open finger at 261 N.
            if not (yield from descend(io, pin.SE3(g.X_WE.rotation, g.X_WE.translation + [0.0, 0.0, z_off]),
                                       passing, q_null=task.posture, speed=0.08, tol=0.004, max_time=1.0)):
                yield from retreat(io, up=0.04, q_null=task.posture)
                return Outcome(False, "grasp: an open finger came down on a fixture above the grasp height "
                                      "(contact requirement 'grasp')")
        z0 = (yield from observe_mean(io, 0.15)).translation[2]
        width = yield from gripper_to(io, 0.0, self.force)
        detail = {"width_m": width, "extent_m": g.extent}
        if width < 0.005 or abs(width - g.extent) > 0.02:
            return Outcome(False, f"grasp: fingers closed to {width * 100:.1f} cm on a "
                                  f"{g.extent * 100:.1f} cm object (missed it)", detail)
        X = io.robot_state().X_WE
        yield from servo(io, pin.SE3(X.rotation, X.translation + [0.0, 0.0, self.lift]), tol=0.01,
              speed=self.lift_speed, max_time=1.0, q_null=task.posture)
        yield from hold(io, 0.5)
        rise = (yield from observe_mean(io)).translation[2] - z0
        width = io.robot_state().width
        detail.update(rise_m=rise, width_m=width)
        if rise < self.min_lift or width < 0.005:
            return Outcome(False, f"grasp: object rose {rise * 100:.1f} cm with the hand "
                                  f"(needs {self.min_lift * 100:.0f}); it slipped", detail)
        return Outcome(True, None, detail)


GRASP = Primitive(
    name="grasp",
    object_env=("ground",),
    robot_object="grasp",
    description="Top-down grasp across the short horizontal extent",
    policy=GraspPolicy,
    time_limit=15.0,
)
