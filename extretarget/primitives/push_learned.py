"""The learned push behind the push primitive's interface: `LearnedPushPolicy` (a `policy.Policy`).

The policy was trained on a floating end effector (`learn/env.py`: a fingertip, or the Panda's own hand
and fingers); on the arm the same 10 Hz planar velocity commands move the TCP through the backend's
Cartesian impedance: the TCP target advances by v * dt every backend tick, leashed to 2 cm ahead of
the TCP (at the push stiffness of 1500 N/m that caps the pushing force at ~30 N, the training
effector's motor limit), at the training height (`push_height`: raised over low obstacles) with the
closed fingers' thin side (1.1 cm half thickness, the fingertip's radius) toward the object. The
observation is built by the same `Observer` from the tracker's pose, the TCP position, (for a hand
policy) the hand's yaw, (for a policy trained with obstacles) the scene's obstacles and (for one
trained seeing the reach) the training hand's reach, `REACH`, 4 cm inside the cut here. The
controller first brings the TCP down 4 cm behind the object (over the top, as the designed push
re-contacts), where the hand's hulls clear the wall and obstacles (`HandClearance`, the designed
push's check), within the arm's reach (`ARM_REACH`) where it can; where a wall or obstacle close
behind the object leaves no room there, it comes down nearer the face, if the hand fits there, and
first pushes the object out with a straight stroke (`_squeeze_in`); the policy then chooses its
own contacts. The policy was trained on 10 s
episodes from such starts; a push that makes no progress for `stall_s` (the hand held off by the
wall, the arm at its reach, the object against an obstacle) gets a new start from where the object
now is (from the next side if it has not moved), as the designed push gives up a face that makes no
progress. Commands out past the arm's reach (`ARM_REACH`) are cut: there the arm snapped back and
swept the object across the table. The policy sees a goal at most `lookahead` ahead on the line to
G_i (`sub_goal`). Where the side beyond G_i is out of reach, an outward push stops where the object
would pass G_i (`goal_stop_reach`); where an overshoot past G_i could not be pushed back (out of
reach, or into a corner at a wall), the policy aims short of G_i (`aim_short`). The push is done when
the object, the hand held still, is inside G_i by two standard errors of its averaged tracked pose
(`surely_within`: with a noise-free tracker, inside G_i).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .. import geometry
from ..examples_data import folder as examples_folder
from .base import (Progress, Task, hand_down, hold, move_joints, nearest_hand_yaw, observe_frames,
                   observe_mean, retreat, servo, surely_within, top_height)
from .policy import Coroutine, CoroutinePolicy, Outcome
from .push_observation import (CONTROL_DT, FINGER_RADIUS, HAND_CLEARANCE, MAX_SPEED, REACH, Observer, obs_layout, planar, rot2, tip_height,
                  within_reach, wrap)
from .hand_clearance import HandClearance
from .push_policy import PushNetwork
from ..hardware import ARM_REACH, CARTESIAN_STIFFNESS, cartesian_stiffness, in_reach

#: m the hand (hull of the hand body and closed fingers) keeps from the wall and obstacles where the
#: learned push's start comes down beside the object; SQUEEZE_CLEARANCE where it squeezes in
#: between the object and a fixture close behind it (the real hand's underside grazes there: the
#: designed push comes down 1 cm off a face 3 cm from the wall and pushes the object out with 0.2 N
#: on the wall).
START_CLEARANCE = 0.008
SQUEEZE_CLEARANCE = 0.002


def push_height(obj, scene, margin: float = 0.01, finger_depth: float = 0.012) -> float:
    """TCP height while pushing: the training height (mid-height of the object), raised so the hand
    body passes `margin` over every obstacle it can clear while the fingertips (7 mm below the TCP)
    stay `finger_depth` below the object's top. The training env has no obstacles; taller ones stay
    the policy's problem."""
    z = tip_height(obj)
    z_max = float(obj.extents[2]) - finger_depth
    for ob in scene.obstacles:
        need = float(ob.size[2]) + margin - HAND_CLEARANCE
        if z < need <= z_max:
            z = need
    return z


def sub_goal(X_WO: pin.SE3, X_WS: pin.SE3, X_WG: pin.SE3, lookahead: float) -> pin.SE3:
    """The learned push's goal for the policy: G_i (X_WG) once the object (X_WO) is within
    `lookahead` of it; before that the point `lookahead` on from the object's projection onto the
    line from S (where the push started) to G_i, turned as far along the turn: a drift off that
    line shows as a lateral error at once, not only when the object nears G_i (where, out by the
    wall, the side to push it back from may be beyond the arm's reach)."""
    (a, yaw_a), (b, yaw_b), (p, _) = planar(X_WS), planar(X_WG), planar(X_WO)
    d = b - a
    L = float(np.linalg.norm(d))
    if float(np.linalg.norm(b - p)) <= lookahead or L < 1e-6:
        return X_WG
    s = float(np.clip((p - a) @ d / L + lookahead, 0.0, L))
    yaw = yaw_a + s / L * wrap(yaw_b - yaw_a)
    return pin.SE3(geometry.yaw_rotation(yaw), np.append(a + s / L * d, X_WG.translation[2]))



def goal_stop_reach(X_WS: pin.SE3, goal, scene, start_gap: float = 0.04) -> float:
    """How far out (m from the robot's base) the TCP may go in a push from X_WS (the object at the
    start) to `goal`: ARM_REACH, or, where the side beyond G_i is out of the arm's reach (the start
    there `start_gap` off the object) and the object starts nearer the base than G_i, not off a
    wall, the distance at which the TCP touches the object's inner side in G_i, plus half the
    position tolerance. An outward push then cannot carry the object past G_i to where no side is
    left to push it back from (the policy, trained with a reach-free far side, overshot there and
    went round; the designed push creeps up in short strokes)."""
    r = float(np.linalg.norm(goal.X.translation[:2]))
    u = _outward(goal.X)
    if float(np.linalg.norm(X_WS.translation[:2])) >= r or _at_wall(goal.X, scene) or \
            not push_back_blocked(goal.X, u, scene, 0.0, start_gap, fixtures=False):
        return ARM_REACH
    return min(ARM_REACH, r - _half_along(scene.object, goal.X, u) - FINGER_RADIUS + 0.5 * goal.pos_tol)


def _outward(X_WG: pin.SE3) -> np.ndarray:
    """The planar unit direction away from the robot's base (the world origin) at X_WG."""
    p = X_WG.translation[:2]
    return p / max(float(np.linalg.norm(p)), 1e-9)


def _at_wall(X_WG: pin.SE3, scene) -> bool:
    """Is the object in X_WG flush against the scene's wall (within 2 cm)?"""
    clear = scene.wall_clearance(X_WG, scene.object)
    return clear is not None and clear < 0.02


def _half_along(obj, X_WO: pin.SE3, d: np.ndarray) -> float:
    """The object's half extent (m) along the planar world direction d, in pose X_WO."""
    return float(np.abs(0.5 * np.asarray(obj.extents[:2], dtype=float)) @ np.abs(rot2(planar(X_WO)[1]).T @ d))


def _hand_options(d: np.ndarray) -> list[np.ndarray]:
    """The hand's rotations for a push along the planar direction d: the fingers' thin side toward
    the object, or turned a quarter turn."""
    return [hand_down(np.append(d, 0.0)), hand_down(np.array([d[1], -d[0], 0.0]))]


def _comes_down_clear(pre: np.ndarray, R: np.ndarray, z: float, clear: HandClearance,
                      clearance: float = START_CLEARANCE) -> bool:
    """Can the hand (rotation R) come straight down at `pre` to TCP height z, `clearance` clear of
    the wall and obstacles? The fixtures are boxes standing on the ground and the hand widens
    upward, so the lowest pose of the descent is the one to check."""
    return clear.distance(pin.SE3(R, np.append(pre, z))) >= clearance


#: m from the object's face: starts nearer than the 4 cm one where a wall or obstacle behind the
#: object leaves no room for it (the designed push's standoffs, and 1.2 cm: the fingers are 1.1 cm
#: thick either side of the TCP).
SQUEEZE_GAPS = (0.03, 0.024, 0.018, 0.012)


def _squeeze_in(p_face: np.ndarray, d: np.ndarray, hands, z: float, clear: HandClearance):
    """A start (pre, R) `SQUEEZE_GAPS` off the object's face at p_face (outward direction d), the
    farthest where the hand comes down between it and a wall or obstacle SQUEEZE_CLEARANCE clear
    of them; else None."""
    for gap in SQUEEZE_GAPS:
        pre = p_face + gap * d
        for R in hands:
            if _comes_down_clear(pre, R, z, clear, SQUEEZE_CLEARANCE):
                return pre, R
    return None


def aim_short(goal, scene, short: float, start_gap: float = 0.04) -> pin.SE3:
    """The goal the policy aims at for `goal`: G_i moved `short` away from a side of it from which,
    had the object overshot G_i by as much, it could not be pushed back (`push_back_blocked`):
    off a wall, the outward side (away from the robot's base) if it is out of the arm's reach (a
    wall or obstacle there stops the overshoot itself; aiming short of those lost validation
    goals); flush against a wall (which stops an overshoot through it), the side along the wall
    if only one of the two is blocked, by the reach or by an obstacle; else G_i. Success is still
    G_i's. The policy, trained with every side free and in reach, overshoots either way; toward a
    free side it brings the object back, toward a blocked one it pushes it to and fro (out by the
    reach) or into the corner (an obstacle at the wall), and never back."""
    if short <= 0.0:
        return goal.X
    if not _at_wall(goal.X, scene):
        u = _outward(goal.X)
        away = u if push_back_blocked(goal.X, u, scene, short, start_gap, fixtures=False) else None
    else:
        t = np.asarray(scene.wall.tangent_W[:2], dtype=float)
        blocked = [push_back_blocked(goal.X, d, scene, short, start_gap) for d in (t, -t)]
        away = (t if blocked[0] else -t) if blocked[0] != blocked[1] else None
    if away is None:
        return goal.X
    return pin.SE3(goal.X.rotation, goal.X.translation - short * np.append(away, 0.0))


def push_back_blocked(X_WG: pin.SE3, d: np.ndarray, scene, overshoot: float, start_gap: float,
                      fixtures: bool = True) -> bool:
    """Could the object, `overshoot` past X_WG in the planar direction d, not be pushed back? The
    start for that push, `start_gap` off the object's side toward d, is out of the arm's reach, or
    (with `fixtures`) fingers or hand body (either hand yaw) would come down on the wall or an
    obstacle there."""
    pre = X_WG.translation[:2] + (overshoot + _half_along(scene.object, X_WG, d) + FINGER_RADIUS + start_gap) * d
    if not in_reach(pre):
        return True
    if not fixtures:
        return False
    z, clear = push_height(scene.object, scene), HandClearance(scene)
    return not any(_comes_down_clear(pre, R, z, clear) for R in _hand_options(-d))


#: The shipped policy (trained by `extretarget train-push`).
DEFAULT_POLICY = examples_folder("policies") / "push.npz"


class ArmPusher:
    """The learned push's actuation on the arm, shared by the controller and the Panda training
    env: the approach, then 10 Hz planar TCP velocity commands through Cartesian impedance, and the
    policy's observation there."""

    def __init__(self, io, task: Task, obs_dim: int, stiffness: float = float(CARTESIAN_STIFFNESS[0]), leash: float = 0.02,
                 start_gap: float = 0.04, lookahead: float | None = None, goal_stop: bool = False,
                 short: float = 0.0, clearance: float = 0.008):
        """`io`: the `policy.PolicyIO` of the tick being run (kept: it always shows the current
        tick). The episode starts with the coroutine `start()`. `clearance`: m from the wall and
        the obstacles within which no command moves the hand closer (the designed push's
        `push_clearance`)."""
        self.io, self.task, self.leash, self.start_gap = io, task, leash, start_gap
        self.clearance = clearance
        self.lookahead, self.goal_stop = lookahead, goal_stop
        self.X_aim = aim_short(task.goal, task.scene, short, start_gap)
        self.K = cartesian_stiffness(stiffness)
        self.z = push_height(task.scene.object, task.scene)
        # the hand's hulls against this scene's fixtures (the designed push's check), once per push
        self.clear = HandClearance(task.scene)
        io.command_gripper(0.0)
        self.ticks = max(1, round(CONTROL_DT / io.control_dt))
        # A policy trained on the hand also sees the hand's yaw (held while pushing), one trained
        # with obstacles the scene's, one trained seeing the reach the training hand's (the more cautious).
        self.sees_hand, self.sees_obstacles, self.sees_reach = obs_layout(obs_dim)
        self.posture = task.posture
        self.turn = 0

    def start(self, turn: int = 0) -> Coroutine:
        """The policy's episode start: the approach (from the `turn`-th candidate side), a fresh
        observer (no velocity history yet) and the velocity target at the TCP."""
        b, task = self.io, self.task
        X = b.observe_object()
        self.R, self.posture, squeezed = yield from self._approach(X, self.posture, turn)
        if squeezed is not None:
            # Started from there, between the object and a wall or obstacle, the policy (trained
            # from 4 cm starts with the hand free) pushed along the fixture, not out: a straight
            # stroke 5 cm toward the object's centre first, then the usual start.
            yield from servo(b, pin.SE3(self.R, np.append(self.tcp_xy() - (self.start_gap + 0.01) * squeezed, self.z)),
                  tol=0.01, speed=0.05, max_time=1.0, q_null=self.posture)
            yield from self.back_off(0.02, up=0.0)
            X = b.observe_object()
            self.R, self.posture, _ = yield from self._approach(X, self.posture, turn, squeeze=False)
        self.X_start = X
        hand = math.atan2(self.R[1, 0], self.R[0, 0]) if self.sees_hand else None
        self.observer = Observer(self.X_aim, task.scene.object, task.scene.wall, dt=CONTROL_DT, hand_yaw=hand,
                                 obstacles=task.scene.obstacles if self.sees_obstacles else None,
                                 reach=REACH if self.sees_reach else None)
        self.target = b.robot_state().X_WE.translation.copy()
        self.target[2] = self.z
        self.reach = goal_stop_reach(X, task.goal, task.scene, self.start_gap) if self.goal_stop else ARM_REACH

    def back_off(self, distance: float, up: float) -> Coroutine:
        """The TCP `distance` straight away from the object's centre, then `up`."""
        p_obj, _ = planar(self.io.observe_object())
        away = self.tcp_xy() - p_obj
        away = distance * away / max(float(np.linalg.norm(away)), 1e-6)
        yield from retreat(self.io, up=up, back_W=np.append(away, 0.0), q_null=self.posture)

    def restart(self) -> Coroutine:
        """Off the object (2 cm away from its centre, then up) and a new start behind it, as at the
        beginning: a push that stalled gets another episode from where the object now is. If the
        object has not moved since the last start (1 cm, 5 deg), the same start would repeat the
        same push: the start is then the next candidate around the object."""
        yield from self.back_off(0.02, up=0.0)
        X = self.io.observe_object()
        moved = float(np.linalg.norm(X.translation - self.X_start.translation)) > 0.01 or \
            geometry.rotation_angle(X.rotation, self.X_start.rotation) > math.radians(5.0)
        self.turn = 0 if moved else self.turn + 1
        yield from self.start(self.turn)

    def tcp_xy(self) -> np.ndarray:
        return self.io.robot_state().X_WE.translation[:2].copy()

    def observe(self, X_WO: pin.SE3, action: np.ndarray) -> np.ndarray:
        if self.lookahead is not None:
            self.observer.retarget(sub_goal(X_WO, self.X_start, self.X_aim, self.lookahead))
        return self.observer(X_WO, self.tcp_xy(), action)

    def command(self, action: np.ndarray) -> Coroutine:
        """One control step: the target advances at the commanded velocity, leashed to the TCP."""
        b = self.io
        tcp = b.robot_state().X_WE.translation
        # Not out past the arm's reach (there the elbow hits its limit and the arm snaps back), nor
        # past where the object would be pushed beyond an unreachable G_i (`goal_stop_reach`).
        v = within_reach(self.observer.R_g @ (MAX_SPEED * np.asarray(action, dtype=float)), tcp[:2], self.reach)
        # The training effector is velocity controlled: a new command keeps no lead but the part
        # along the new velocity (a stale lead would carry the TCP on after a stop, up to the leash).
        speed = float(np.linalg.norm(v))
        lead = max(float((self.target[:2] - tcp[:2]) @ v) / speed, 0.0) if speed > 1e-9 else 0.0
        at_tcp = np.append(tcp[:2], self.target[2])
        kept = at_tcp + np.append(lead / speed * v, 0.0) if speed > 1e-9 else at_tcp
        # the kept lead is a new target too: one kept toward an obstacle was sent 3 mm inside it (94 N)
        self.target = self._guarded(kept, at_tcp)
        for _ in range(self.ticks):
            tcp = b.robot_state().X_WE.translation
            p = self.target.copy()
            p[:2] += v * b.control_dt
            ahead = p[:2] - tcp[:2]
            n = float(np.linalg.norm(ahead))
            if n > self.leash:
                p[:2] = tcp[:2] + ahead * (self.leash / n)
            self.target = self._guarded(p, self.target)
            b.command_cartesian(pin.SE3(self.R, self.target), stiffness=self.K, q_null=self.posture)
            yield

    def _guarded(self, p: np.ndarray, before: np.ndarray) -> np.ndarray:
        """The target p, or `before` where p is within `clearance` of a fixture and closer to it
        than `before` (a push that cannot go on stalls and restarts): the network's actions pressed
        fingers on obstacles at 20-50 N."""
        d = self.clear.distance(pin.SE3(self.R, p))
        return before if d < self.clearance and d < self.clear.distance(pin.SE3(self.R, before)) else p

    def hold_still(self, seconds: float) -> Coroutine:
        """Hold the TCP where it is (the velocity target stays where it was)."""
        self.io.command_cartesian(pin.SE3(self.R, np.append(self.tcp_xy(), self.z)), stiffness=self.K,
                                  q_null=self.posture)
        yield from hold(self.io, seconds)

    def _approach(self, X: pin.SE3, posture, turn: int = 0, squeeze: bool = True):
        """TCP down beside the object, on the side away from the goal (clear of the wall); returns
        the hand's rotation, the posture and, for a start squeezed in between the object and a
        wall or obstacle (`_squeeze_in`, only with `squeeze`), the direction from the object to it
        (else None)."""
        io, task, z = self.io, self.task, self.z
        p, yaw = planar(X)
        half = 0.5 * np.asarray(task.scene.object.extents[:2], dtype=float)
        to_goal = task.goal.X.translation[:2] - p
        base = math.atan2(to_goal[1], to_goal[0]) + math.pi if np.linalg.norm(to_goal) > 1e-3 else yaw
        R_O, wall = rot2(yaw), task.scene.wall

        def face(d):                    # m from the object's centre to its outline along d
            return float(np.min(half / np.maximum(np.abs(R_O.T @ d), 1e-9)))

        # Candidates around the object, nearest the side away from the goal first, the hand's thin
        # side toward the object or turned a quarter turn (in a scene with a wall, the one with the
        # hand body's long side along the wall first: the body then stops the fingers the least
        # short of it): the first where fingers and hand body come down clear of the wall and
        # obstacles (or, with `squeeze`, the fingers fit nearer the face), within the arm's reach;
        # else the first such; else straight behind.
        options = []
        for k in range(12):
            ang = base + (k + 1) // 2 * (math.pi / 6) * (1 if k % 2 else -1)
            d = np.array([math.cos(ang), math.sin(ang)])
            pre = p + (face(d) + self.start_gap) * d
            hands = _hand_options(-d)
            if wall is not None:        # the hand body's long side along the wall, nearer to it
                hands.sort(key=lambda R: abs(float(R[:2, 1] @ wall.normal_W[:2])))
            for R in hands:
                if _comes_down_clear(pre, R, z, self.clear):
                    options.append((pre, R, None))
                    break
            else:
                near = _squeeze_in(p + face(d) * d, d, hands, z, self.clear) if squeeze else None
                if near is not None:
                    options.append((*near, d))
        if not options:
            d = np.array([math.cos(base), math.sin(base)])
            options = [(p + (face(d) + self.start_gap) * d, hand_down(np.append(-d, 0.0)), None)]
        reach = [o for o in options if in_reach(o[0], task.workspace)] or options
        pre, R, squeezed = reach[turn % len(reach)]
        R = nearest_hand_yaw(R, io.robot_state().X_WE.rotation)
        top = top_height(X, task.scene.object)
        tcp = io.robot_state().X_WE
        high = max(top + 0.06, tcp.translation[2])
        yield from servo(io, pin.SE3(tcp.rotation, np.append(tcp.translation[:2], high)), tol=0.02, speed=0.3,
              max_time=0.5, q_null=posture)
        if task.posture_at is not None:
            q = task.posture_at(X)
            if q is not None:
                posture = q
                yield from move_joints(io, q)
                # From over the object, not from as high as the TCP was before: the move out to a
                # start near the reach, from up there, straightened the elbow (joint 4 at its
                # limit), where the impedance cannot bend it again and the push stalled.
                high = max(top + 0.06, io.robot_state().X_WE.translation[2])
        yield from servo(io, pin.SE3(R, np.append(pre, high)), tol=0.015, speed=0.3, max_time=0.5, q_null=posture)
        yield from servo(io, pin.SE3(R, np.append(pre, z)), tol=0.006, speed=0.2, max_time=0.5, q_null=posture)
        return R, posture, squeezed


@dataclass
class LearnedPushPolicy(CoroutinePolicy):
    policy: PushNetwork | str | Path | None = None
    stiffness: float = float(CARTESIAN_STIFFNESS[0])
    leash: float = 0.02             # m the TCP target may run ahead of the TCP
    start_gap: float = 0.04         # m from the object's outline where the policy takes over
    stall_s: float | None = 3.0     # s without progress toward G_i before a fresh start (None: never)
    lookahead: float | None = 0.10  # m: the policy's goal at most this far ahead (None: G_i itself)
    goal_stop: bool = True          # no outward push past an unreachable G_i (`goal_stop_reach`)
    short: float = 0.03             # m the policy aims short of G_i out near the reach (`aim_short`)
    # (lookahead and short chosen on validation sets, never the acceptance sets)

    def __post_init__(self):
        if not isinstance(self.policy, PushNetwork):
            self.policy = PushNetwork.load(DEFAULT_POLICY if self.policy is None else self.policy)

    def run(self, io, task: Task) -> Coroutine:
        goal = task.goal
        arm = ArmPusher(io, task, self.policy.obs_dim, self.stiffness, self.leash, self.start_gap,
                        self.lookahead, self.goal_stop, self.short)
        yield from arm.start()
        p_g, yaw_g = planar(goal.X)
        action = np.zeros(2)
        t0 = io.time()
        progress = Progress(self.stall_s or math.inf, t0)
        restarts = 0
        confirm_after = t0          # a failed confirmation lets the policy act for a while first
        while True:
            X = io.observe_object()
            p, yaw = planar(X)
            e, dyaw = float(np.linalg.norm(p - p_g)), wrap(yaw - yaw_g)
            if progress.stalled(e / goal.pos_tol + math.degrees(abs(dyaw)) / goal.rot_tol_deg,
                                io.time()):
                yield from arm.restart()
                restarts += 1
                action = np.zeros(2)
                progress = Progress(self.stall_s or math.inf, io.time())
                continue
            obs = arm.observe(X, action)
            if io.time() - t0 > task.time_limit:
                return Outcome(False, f"learned push did not reach G_i in {task.time_limit:.0f} s "
                                      f"({e * 100:.1f} cm, {math.degrees(dyaw):.0f} deg left, "
                                      f"{restarts} restarts)",
                               {"pos_err": e, "rot_err_deg": math.degrees(abs(dyaw)),
                                "restarts": restarts})
            if goal.contains(X) and io.time() >= confirm_after:
                # Hold still: done only if the object, stopped, is inside on the frames of 0.25 s
                # (one frame of a noisy tracker passed objects 2-3 cm off).
                yield from arm.hold_still(0.25)
                if surely_within(goal, (yield from observe_frames(io, 0.25))):
                    break
                arm.observer.prev = None
                confirm_after = io.time() + 0.5
                continue
            action = self.policy(obs)
            yield from arm.command(action)
        yield from arm.back_off(0.03, up=0.06)
        X = yield from observe_mean(io, 0.3)
        pos = float(np.linalg.norm(X.translation - goal.X.translation))
        rot = math.degrees(geometry.rotation_angle(goal.X.rotation, X.rotation))
        detail = {"pos_err": pos, "rot_err_deg": rot, "restarts": restarts}
        if not goal.contains(X):
            return Outcome(False, f"learned push ended {pos * 100:.1f} cm, {rot:.0f} deg from G_i", detail)
        return Outcome(True, None, detail)
