"""pivot: Pivot against the wall: stand the object up about its wall-side bottom edge.

Controller (designed, compliant, closed loop on the observed object pose). The object lies against
the wall; the closed fingers press on the face opposite the wall. The motion is a trammel of
Archimedes, not a rotation about a fixed edge: the top wall-side edge slides down the wall while
the bottom wall-side edge slides away from it, and the far face's centre P follows

    P(θ) = ((h/2) sin θ + L cos θ,  L sin θ + (h/2) cos θ)      (distance from the wall, height)

for a box of length L along the wall normal and height h, θ the tilt of its long axis. Every tick
the controller reads the object pose, computes θ and P, and sets a Cartesian-impedance target a
lead Δθ ahead along that arc plus a small offset into the face: the impedance turns the offsets
into a lifting force (tangential) and a normal force (friction at the finger), so the fingers
follow the face instead of a fixed path (the feasibility probe: a fixed-path arc fails, the closed
loop succeeds). The object's centre is steered along the wall toward G_i's meanwhile: along the
wall tangent the target is the hand's own place plus the remaining error (capped; the fingers'
friction on the face carries the object with them), since the stood pose's place along the wall is
wherever the pivot leaves it. A lift whose tilt stalls (the fingers slid up the face) or whose object
falls back is pressed again, deeper. It stops near vertical, retreats and lets the object settle; success
= the object upright (within 15 deg), resting against the wall, and inside G_i's ε-ball, as for
every other primitive: a pivot that ends a task must leave the object where the task wants it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .. import geometry
from ..hardware import CARTESIAN_STIFFNESS, GRIP_FORCE, cartesian_stiffness
from .base import Primitive, Task, hand_down, hold, observe_mean, retreat, servo
from .policy import Coroutine, CoroutinePolicy, Outcome


@dataclass(frozen=True)
class PivotGeometry:
    """How the object sits against the wall at the start (axes fixed in the object frame)."""

    axis_O: np.ndarray      # object-frame unit axis pointing from the wall end to the robot end
    up_O: np.ndarray        # object-frame unit axis pointing up at the start
    length: float           # extent along axis_O, m
    height: float           # extent along up_O, m
    center_O: np.ndarray
    normal_W: np.ndarray    # wall normal toward the robot (horizontal)

    @classmethod
    def of(cls, X_WO: pin.SE3, extents, center_O, normal_W) -> "PivotGeometry":
        R = X_WO.rotation
        axes = np.vstack([np.eye(3), -np.eye(3)])
        axis = axes[np.argmax(axes @ (R.T @ normal_W))]
        up = axes[np.argmax(axes @ (R.T @ np.array([0.0, 0.0, 1.0])))]
        ext = np.asarray(extents, dtype=float)
        return cls(axis, up, float(ext @ np.abs(axis)), float(ext @ np.abs(up)),
                   np.asarray(center_O, dtype=float), np.asarray(normal_W, dtype=float))

    def tilt(self, X_WO: pin.SE3) -> float:
        """θ: elevation of the long axis above the horizontal, toward the robot."""
        d = X_WO.rotation @ self.axis_O
        return math.atan2(d[2], float(d @ self.normal_W))

    def face_point(self, X_WO: pin.SE3) -> np.ndarray:
        """Centre of the face opposite the wall, in W."""
        return X_WO.act(self.center_O + 0.5 * self.length * self.axis_O)

    def stood_pose(self, X_WO: pin.SE3, wall) -> pin.SE3:
        """Where the trammel motion ends: long axis up, the former top face against the wall."""
        z = np.array([0.0, 0.0, 1.0])
        n = self.normal_W
        third_O = np.cross(self.axis_O, self.up_O)
        R = np.column_stack((z, -n, np.cross(z, -n))) @ np.vstack((self.axis_O, self.up_O, third_O))
        t = wall.tangent_W
        c0 = X_WO.act(self.center_O)
        c = wall.p_WF + 0.5 * self.height * n + 0.5 * self.length * z + t * float((c0 - wall.p_WF) @ t)
        return pin.SE3(R, c - R @ self.center_O)

    def arc(self, theta: float) -> np.ndarray:
        """P(θ) as (distance from the wall, height)."""
        L, h = self.length, self.height
        return np.array([0.5 * h * math.sin(theta) + L * math.cos(theta),
                         L * math.sin(theta) + 0.5 * h * math.cos(theta)])


@dataclass
class PivotPolicy(CoroutinePolicy):
    lead: float = 0.03              # m along the arc ahead of the face centre
    # m into the face (includes the finger's half thickness): the normal force that lets finger
    # friction carry the lift (the lead's offset is mostly upward); at 1.2 cm the fingers slid up
    # to the face's top edge and the pivot stalled under more friction than modelled
    push: float = 0.016
    stiffness: float = float(CARTESIAN_STIFFNESS[0])   # N/m, translational Cartesian stiffness while pivoting
    stop_deg: float = 86.0          # stop pushing at this tilt
    steer_gain: float = 1.0         # m of target offset along the wall per m of error toward G_i
    max_steer: float = 0.01         # m, its limit: 15 N (at 2 cm, 0.5 cm: more trials ended off G_i)
    # no 2 deg more tilt in this long: the fingers slid up the face (traced: to its top edge at
    # 30 deg, the lift target then at the hand) or off it
    stall_s: float = 1.5
    backoff: float = 0.03           # m back from the face before pressing again
    push_step: float = 0.006        # m more into the face at each new press (≈ 9 N)
    push_max: float = 0.028
    success_deg: float = 15.0       # upright within this after settling
    settle_s: float = 1.0

    def run(self, io, task: Task) -> Coroutine:
        scene = task.scene
        if scene.wall is None:
            return Outcome(False, "pivot needs a wall (contact requirement 'wall')")
        n = scene.wall.normal_W
        X_WO = yield from observe_mean(io)
        geo = PivotGeometry.of(X_WO, scene.object.extents, scene.object.center_O, n)
        io.command_gripper(0.0, GRIP_FORCE)
        t0 = io.time()
        q_null = task.posture
        push, presses = self.push, 0
        while True:
            presses += 1
            lifted = yield from self.lift(io, task, geo, X_WO, push, t0)
            if lifted:
                break
            if io.time() - t0 > task.time_limit:
                tilt = math.degrees(geo.tilt(io.observe_object()))
                return Outcome(False, f"pivot stalled at {tilt:.0f} deg after {presses} "
                                      f"press{'es' if presses > 1 else ''} (time limit {task.time_limit:.0f} s)",
                               {"tilt_deg": tilt, "presses": presses})
            # The tilt stalled (the fingers slid up the face, their lift outside the friction
            # cone, or off it) or the object fell back: back off, let the object settle, and press
            # again at the face centre with more normal force.
            yield from retreat(io, up=0.01, back_W=self.backoff * (X_WO.rotation @ geo.axis_O), q_null=q_null)
            yield from hold(io, self.settle_s)
            X_WO = yield from observe_mean(io)
            push = min(push + self.push_step, self.push_max)
        # Withdraw up and away from the wall, then let the object settle on its own.
        yield from retreat(io, up=0.06, back_W=0.06 * n, q_null=q_null)
        yield from hold(io, self.settle_s)
        return (yield from self.judge(io, task, geo))

    def lift(self, io, task: Task, geo: PivotGeometry, X_WO: pin.SE3, push: float, t0: float) -> Coroutine:
        """Press on the face centre, then follow the arc up. Returns True near upright, False when
        the tilt gained nothing for `stall_s`, the object fell back from past 45 deg, or time ran out."""
        n, t_W = task.scene.wall.normal_W, task.scene.wall.tangent_W
        c_G = task.goal.X.act(np.asarray(task.scene.object.center_O, dtype=float))   # G_i's centre
        R_hand = hand_down(-n)
        K = cartesian_stiffness(self.stiffness)
        q_null = task.posture
        # Press: approach the face centre until touching (the start may be only near σ^q).
        yield from servo(io, pin.SE3(R_hand, geo.face_point(X_WO) + 0.01 * n), tol=0.006,
                         max_time=1.0, speed=0.05, stiffness=K, q_null=q_null)
        theta_max, t_gain = geo.tilt(X_WO), io.time()
        while True:
            X_WO = io.observe_object()
            theta = geo.tilt(X_WO)
            if theta >= math.radians(self.stop_deg):
                return True
            if io.time() - t0 > task.time_limit:
                return False
            if theta > theta_max + math.radians(2.0):
                theta_max, t_gain = theta, io.time()
            if io.time() - t_gain > self.stall_s:
                return False
            if theta < math.radians(20.0) and theta_max > math.radians(45.0):
                return False
            P = geo.face_point(X_WO)
            p_E = io.robot_state().X_WE.translation
            dtheta = self.lead / geo.length
            du, dz = geo.arc(min(theta + dtheta, math.pi / 2)) - geo.arc(theta)
            d_W = X_WO.rotation @ geo.axis_O           # outward normal of the pushed face
            steer = float((c_G - X_WO.act(geo.center_O)) @ t_W) * self.steer_gain
            target = P + du * n + np.array([0.0, 0.0, dz]) - push * d_W
            # Along the wall the target is the hand's own place plus the steering offset: a
            # target there from the face point (off the hand by the object's yaw error) pulled the
            # hand, and with it the object, up to 9 cm along the wall.
            target += (float((p_E - target) @ t_W) + min(max(steer, -self.max_steer), self.max_steer)) * t_W
            io.command_cartesian(pin.SE3(R_hand, target), stiffness=K, q_null=q_null)
            yield

    def judge(self, io, task: Task, geo: PivotGeometry) -> Coroutine:
        X_WO = yield from observe_mean(io)
        tilt = math.degrees(geo.tilt(X_WO))
        wall = task.scene.wall
        corners = geometry.transform_points(X_WO, task.scene.object.corners_O)
        gap = float(np.min((corners[:, :2] - wall.p_WF[:2]) @ wall.normal_W[:2]))
        pos = float(np.linalg.norm(X_WO.translation - task.goal.X.translation))
        rot = math.degrees(geometry.rotation_angle(X_WO.rotation, task.goal.X.rotation))
        detail = {"tilt_deg": tilt, "wall_gap_m": gap, "pos_err": pos, "rot_err_deg": rot}
        if abs(90.0 - tilt) > self.success_deg:
            return Outcome(False, f"object not upright after the pivot (tilt {tilt:.0f} deg)", detail)
        if gap > 0.02:
            return Outcome(False, f"object stands {gap * 100:.1f} cm off the wall after the pivot", detail)
        if not task.goal.contains(X_WO):
            return Outcome(False, f"pivot ended {pos * 100:.1f} cm, {rot:.0f} deg from G_i", detail)
        return Outcome(True, None, detail)


PIVOT = Primitive(
    name="pivot",
    object_env=("ground", "wall"),
    robot_object="antipodal",
    description="Pivot against the wall: stand the object up about its wall-side bottom edge",
    policy=PivotPolicy,
)
