"""push: Push from the side; the policy chooses its own contact.

Designed controller (goal-conditioned, closed loop on the observed object pose; the learned policy
of issue 6 may replace it behind the same interface). Every tick it compares the object pose with
G_i and picks a contact itself:
- the face whose inward normal best matches the direction to the goal, kept with hysteresis (a
  face change must be clearly better, the probe's designed push flip-flopped without it);
- a point offset along that face that turns the object: pushing at r = a n + s t with force -n
  gives a torque -s (t x n)_z, so the sign of the offset follows from the turn wanted (choosing it
  from the push direction turned boxes the wrong way in the probe). Far from G_i the turn steers
  (a pushed face slides on the fingers, so the object goes where its face normal points: turning
  that normal toward the goal keeps it on course), within a window around the goal yaw; near G_i
  it is the goal yaw error;
- a push direction tilted toward the goal within the finger-object friction cone.
Far from G_i the contact point stays put on the face (fingers sliding along a face drag the object
sideways, into the obstacles of the avoidance and retrieval scenes); the commanded point moves at
most `max_speed`, so the object is pushed quasi-statically instead of coasting past G_i. A face
pushed for `stall_s` without progress is given up for another. Re-contacts (a new face or offset, or
the object turned away from the fingers) go over the top of the object, never around it; every pose
and path of a re-contact is checked against the real hand and finger geometry (coal,
`hand_clearance.HandClearance`): the hand orientation and the standoff are the ones the check finds
free, the traverse rises until it is clear, and a face the hand cannot get down beside (or push
without running into a fixture) is given up. While pushing, the pose ahead of the hand is checked
every centimetre of travel, and the push stops short of a fixture. When the face that pushes toward
G_i has no room (the object within a hand's width of the wall or an obstacle, G_i away from it: the
fingers would have to press on the fixture), the push drags the object from its top face instead, as
the pull does (a top contact needs no room beside a face), then goes on pushing. Goals flush
against a wall need nothing special: pushing into the wall uses it as a fence that squares the
face. Done when the observed pose is well inside G_i and stays there; out of time, when it is inside
G_i at all (the same confirmation, short of the aim).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from .. import geometry
from ..hardware import CARTESIAN_STIFFNESS, cartesian_stiffness, in_reach
from ..robot import operating_limits
from .pull import PullPolicy
from .hand_clearance import HandClearance
from .base import (PoseFilter, Primitive, Progress, Task, confirmed_in, descend, hand_down, move_joints,
                   nearest_hand_yaw, observe_mean, retreat, servo, settled_in, top_height)
from .policy import Coroutine, CoroutinePolicy, Outcome


def _cross2(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _yaw_error(R_now: np.ndarray, R_goal: np.ndarray) -> float:
    return float(pin.log3(R_goal @ R_now.T)[2])


@dataclass
class PushPolicy(CoroutinePolicy):
    margin: float = 0.7             # stop when the error is this fraction of the G_i tolerances
    hysteresis: float = 0.35        # alignment gain a new face needs over the current one
    lead: float = 0.012             # m the TCP target runs ahead of the contact point
    max_tilt_deg: float = 20.0      # push direction off the face normal (friction cone 26 deg)
    max_offset: float = 0.85        # contact offset limit, fraction of the face half-length
    yaw_gain: float = 0.5           # m of contact offset per rad of yaw error
    steer_window: float = 0.5       # steering may turn the object this fraction of rot_tol off the goal yaw
    max_speed: float = 0.08         # m/s of the commanded contact point: quasi-static, no coasting
    regrip: float = 0.04            # m the wanted contact offset may move before the fingers re-contact
    filter_tau: float = 0.08        # s, smoothing of the tracked pose (a noisy yaw flips the offset)
    stall_s: float = 4.0            # s without progress on one face before trying another
    stiffness: float = float(CARTESIAN_STIFFNESS[0])
    clearance: float = 0.012        # m the hand keeps from fixtures at the poses it comes down to
    traverse_clearance: float = 0.03  # m over fixtures while crossing over the object
    far_side: float = 0.03          # m sideways from the contact point at which the hand re-contacts
    land_tol: float = 0.02          # m sideways from the contact point within which a re-contact must
                                    # come down: inside far_side (at 2.3 cm it drifted past far_side and
                                    # re-contacted in a loop for 60 s)
    ahead: float = 0.015            # m ahead of the hand checked while pushing
    push_clearance: float = 0.008   # m from a fixture at which a push stops short
    guard_s: float = 0.1            # s between two checks of the hand while pushing
    max_travel: float = 0.2         # m of a face's push checked when choosing the hand orientation
    max_drags: int = 2              # top-contact drags when the face toward G_i has no room
    drag_s: float = 15.0            # s a drag may take
    drag_min_s: float = 6.0         # s left at least to start a drag
    drag_align: float = 0.7         # cos of the angle between a face's push and the way to G_i for a drag
    _workspace = None               # the robot's TCP fence while a push runs (Task.workspace): not a field

    def run(self, io, task: Task) -> Coroutine:
        obj, goal = task.scene.object, task.goal
        X_G = goal.X
        p_G = X_G.translation[:2].copy()
        ext = np.asarray(obj.extents, dtype=float)
        center_O = np.asarray(obj.center_O, dtype=float)     # a computed model property: once
        K = cartesian_stiffness(self.stiffness)
        t0 = io.time()
        face = None
        pushed = None                   # the face the fingers last pushed or came down beside
        blocked: set[int] = set()
        blocked_at = np.zeros(2)
        cmd = None                      # commanded TCP position, rate-limited toward the target
        s_held = None                   # contact offset along the face pushed
        progress = Progress(self.stall_s, t0)
        self._posture, self._first = task.posture, True
        io.command_gripper(0.0)
        observe = PoseFilter(self.filter_tau)
        # the hand geometry against this scene's fixtures, built once per push
        self._clear = HandClearance(task.scene)
        self._workspace = task.workspace
        lo, hi = operating_limits(task.scene.robot.model)
        self._q7_range = (float(lo[6]), float(hi[6]))
        hand_k = 0                      # which of the face's two hand orientations is in use
        s_raw_held = None               # the unlimited offset the held contact was chosen for
        guard_at = -np.inf              # time of the last look-ahead check
        self._drags = 0                 # top-contact drags so far
        paused_at = None                # (face, least error) when the stall clock was last paused
        while True:
            X = observe(io)
            e = p_G - X.translation[:2]
            dist = math.sqrt(e.dot(e))      # np.linalg.norm's value, without its wrapper (per tick)
            yaw_err = _yaw_error(X.rotation, X_G.rotation)
            if dist < self.margin * goal.pos_tol and abs(math.degrees(yaw_err)) < self.margin * goal.rot_tol_deg:
                # done only if the object stays inside once it stops
                if (yield from confirmed_in(io, goal, io.robot_state().X_WE, K, self._posture)):
                    break
                continue
            now = io.time()            # until the next step (or a motion: re-contact, retreat)
            if now - t0 > task.time_limit:
                # out of time, yet maybe inside G_i short of the aim: judged as any other end
                if (yield from confirmed_in(io, goal, io.robot_state().X_WE, K, self._posture)):
                    break
                return Outcome(False, f"push did not reach G_i in {task.time_limit:.0f} s "
                                      f"({dist * 100:.1f} cm, {math.degrees(yaw_err):.0f} deg left)",
                               {"pos_err": dist, "rot_err_deg": math.degrees(yaw_err)})
            faces = self._faces(X, ext, center_O)
            # A face pushed without progress toward G_i (the object jammed against the wall or an
            # obstacle, or the fingers against a fixture) is given up like a face the fingers cannot
            # reach. Not near G_i: turning in place is slow progress, not a jam.
            near = dist <= 2.0 * goal.pos_tol       # turning into G_i rather than travelling
            stalled = progress.stalled(dist / goal.pos_tol + abs(math.degrees(yaw_err)) / goal.rot_tol_deg, now)
            if stalled and face is not None and not near:
                blocked.add(face)
                blocked_at = X.translation[:2].copy()
                face = None
                progress.since = now
            u = e / dist if dist > 1e-3 else None
            score = [-float(f["n"].dot(u)) for f in faces] if u is not None else [0.0] * len(faces)
            # A face the fingers could not get down beside stays out until the object has moved.
            if blocked and np.linalg.norm(X.translation[:2] - blocked_at) > 0.02:
                blocked = set()
            for k in blocked:
                score[k] -= 10.0
            best = score.index(max(score))      # the first largest, as np.argmax
            # Faces change only for translation: in the turning regime near the goal u is noise.
            translating = u is not None and dist > 0.75 * goal.pos_tol
            if face is None or (face in blocked and best != face) or \
                    (translating and score[best] > score[face] + self.hysteresis):
                face = best
                contact = True
            else:
                contact = False
            f = faces[face]
            z = max(0.5 * f["h"], 0.02)
            n = f["n"]
            heading = math.atan2(-_cross2(n, u), -float(n.dot(u))) if u is not None else 0.0
            # Steer for a miss at G_i, not for heading noise: a heading whose miss there (dist sin h)
            # stays within half the stopping margin needs no turn (4-12 cm from G_i tracker noise
            # flipped the wanted contact offset end to end, each flip a 2-4 s re-contact: 20 in 60 s).
            slack = math.asin(min(1.0, 0.5 * self.margin * goal.pos_tol / max(dist, 1e-6)))
            turn_by = yaw_err if near else self._steer(math.copysign(max(abs(heading) - slack, 0.0), heading),
                                                       yaw_err, goal)
            s_want = self._turning_offset(f, turn_by)
            # Far from G_i the contact point stays fixed on the face (sliding the fingers along a
            # face drags the object sideways, off course); a clearly different offset is a new
            # contact, from above, limited to where the hand can get down. Near G_i, turning in
            # place, the fingers follow the offset (the look-ahead check guards them).
            if near:
                s_held = s_want
            elif contact or s_held is None or abs(s_want - s_raw_held) > self.regrip:
                s_raw_held = s_want
                s_held = self._offset(f, s_want, z)
                contact = True
            s = s_held
            d = -f["n"]
            if u is not None and dist > 0.5 * goal.pos_tol:
                tilt = min(max(heading, -math.radians(self.max_tilt_deg)), math.radians(self.max_tilt_deg))
                d = geometry.yaw_rotation(tilt)[:2, :2] @ d
            p_c = f["c"] + s * f["t"]
            tcp = io.robot_state().X_WE
            p_tcp = tcp.translation
            off = p_c - p_tcp[:2]
            # sideways |off x n| (n a unit vector), out from the face -off.n, above the push height
            far = abs(_cross2(off, n)) > self.far_side or float(off.dot(n)) > 0.015 or abs(p_tcp[2] - z) > 0.03
            if contact or far:
                cmd, guard_at = None, -np.inf
                k = self._free_hand(f, p_c, z, travel=float(np.clip(e @ -f["n"], 0.0, self.max_travel)))
                t_recontact = now
                if k is not None and (yield from self._recontact(io, task, X, f, p_c, z,
                                                     nearest_hand_yaw(self._hands(f)[k], tcp.rotation,
                                                                      float(io.robot_state().q[6]), self._q7_range))):
                    # The stall clock counts pushing, not the way to a face (on robot-sim's FR3 a
                    # re-contact took 3.5-6 s of the 4 s stall_s: the face was given up as the
                    # fingers arrived); but a re-contact again on the same face, with no progress
                    # since the last, is a push that is not working (it looped for 60 s).
                    hand_k, pushed = k, face
                    if (face, progress.least) != paused_at:
                        progress.since += io.time() - t_recontact
                        paused_at = (face, progress.least)
                    continue
                if (yield from settled_in(io, goal, 0.2)):
                    break               # in G_i already, and no room to push any closer
                drag, face, cmd, blocked, blocked_at = yield from self._give_up_face(io, task, X, f, u, dist, t0, face,
                                                                          blocked, progress)
                if drag:
                    break
                continue
            # in contact: the orientation nearest the hand's (a half turn is made only in the air)
            R = nearest_hand_yaw(self._hand(f, hand_k), tcp.rotation)
            # Near the goal, small steps (the object coasts); the turning term only while far.
            turning = abs(math.degrees(yaw_err)) > self.margin * goal.rot_tol_deg
            turn_need = f["b"] * abs(turn_by) if not near or turning else 0.0
            step = min(self.lead, max(dist, turn_need) + 0.003)
            x, y = p_c + step * d - 0.004 * n
            target = np.array([x, y, z])
            # The target follows the object, so unlimited it runs away with it (25 cm/s seen in
            # retrieval trials; the object then coasts past G_i into the next obstacle).
            if cmd is None:
                cmd = tcp.translation.copy()
            delta = target - cmd
            reach = self.max_speed * io.control_dt
            cmd = cmd + delta * min(1.0, reach / max(math.sqrt(delta.dot(delta)), 1e-9))
            # No command brings the hand within push_clearance of the wall or an obstacle (each
            # tick: the target follows the face, which slid sideways as the object turned, and the
            # hand was pressed on the wall at 21 N); every `guard_s`, the hand where it is and moved
            # a little ahead too. Not clear: stop short, this face is done (or G_i reached).
            X_cmd = pin.SE3(R, cmd)
            looks = now - guard_at >= self.guard_s
            if looks:
                guard_at = now
            if self._clear.distance(X_cmd) < self.push_clearance or (looks and min(
                    self._clear.distance(tcp), self._clear.distance(
                        pin.SE3(R, np.append(tcp.translation[:2] + self.ahead * d, z)))) < self.push_clearance):
                cmd = None
                if (yield from settled_in(io, goal, 0.2)):
                    break
                yield from retreat(io, up=0.0, back_W=np.append(0.02 * f["n"], 0.0), speed=0.05,
                                   q_null=self._posture)
                drag, face, cmd, blocked, blocked_at = yield from self._give_up_face(io, task, X, f, u, dist, t0, face,
                                                                                     blocked, progress)
                if drag:
                    break
                continue
            io.command_cartesian(X_cmd, stiffness=K, q_null=self._posture)
            pushed = face
            yield
        # Off the face last pushed (if any) horizontally first, so lifting cannot drag the object;
        # not off the face just chosen to push next, which the fingers may not be beside (backing
        # off it, their back pushed the object 1.7 cm on past G_i).
        if face is not None and pushed is not None:
            yield from retreat(io, up=0.0, back_W=np.append(0.02 * faces[pushed]["n"], 0.0), speed=0.05,
                    q_null=self._posture)
        yield from retreat(io, up=0.06, q_null=self._posture)
        X = yield from observe_mean(io, 0.3)
        pos = float(np.linalg.norm(X.translation[:2] - X_G.translation[:2]))
        rot = math.degrees(abs(_yaw_error(X.rotation, X_G.rotation)))
        detail = {"pos_err": pos, "rot_err_deg": rot}
        if not goal.contains(X):
            return Outcome(False, f"push ended {pos * 100:.1f} cm, {rot:.0f} deg from G_i", detail)
        return Outcome(True, None, detail)

    def _steer(self, heading: float, yaw_err: float, goal) -> float:
        """How far to turn the object while travelling to G_i: a face pushed off its normal slides,
        so the object goes where its face normal points, not where the hand pushes; turning -n
        toward the goal (by `heading`) keeps it on course, the yaw staying within `steer_window`
        of the goal yaw meanwhile. (Near G_i the turn is the goal yaw error alone.)"""
        window = self.steer_window * math.radians(goal.rot_tol_deg)
        return float(min(max(heading, yaw_err - window), yaw_err + window))

    def _turning_offset(self, f: dict, turn_by: float) -> float:
        """Contact offset s along face f that turns the object by `turn_by`: pushing at
        r = a n + s t with force -n gives a torque -s (t x n)_z."""
        limit = self.max_offset * f["b"]
        return min(max(-self.yaw_gain * turn_by / _cross2(f["t"], f["n"]), -limit), limit)

    def _offset(self, f: dict, s: float, z: float) -> float:
        """The offset s, or less where the hand could not get down beside the face's end."""
        return next((k * s for k in (1.0, 0.5) if self._free_hand(f, f["c"] + k * s * f["t"], z) is not None), 0.0)

    @staticmethod
    def _hand(f: dict, k: int) -> np.ndarray:
        """Hand orientation k of `_hands(f)`, built alone (the push loop needs one per tick)."""
        return hand_down(f["n"] if k == 0 else f["t"])

    @staticmethod
    def _hands(f: dict) -> list[np.ndarray]:
        """The two hand orientations for pushing face f: the thin side of the closed fingers (1 cm
        half thickness) toward the face, and the hand turned 90 deg (closing axis along the normal)."""
        return [PushPolicy._hand(f, 0), PushPolicy._hand(f, 1)]

    def _touch(self, f: dict, p_c, z: float, R: np.ndarray, standoff: float = 0.0) -> pin.SE3:
        """TCP pose with the fingers `standoff` m out from face f at p_c (hand at R)."""
        n = np.append(f["n"], 0.0)
        return pin.SE3(R, np.append(p_c, z) + (self._clear.reach(R, -n) + standoff) * n)

    def _free_hand(self, f: dict, p_c, z: float, travel: float = 0.0) -> int | None:
        """Which hand orientation (index into `_hands`) can come down beside face f at p_c and
        push it, by coal distances of the real hand: the fingers touching the face and 1 cm out
        from it clear of every fixture by `clearance`, and, preferably, still clear after pushing
        the face `travel` m. The thin side first; None if neither can come down."""
        # within the arm's reach: past it the arm stretched to its joint limits, shook and swung
        # the hand into the wall (169 N)
        down = [k for k, R in enumerate(self._hands(f))
                if in_reach(self._touch(f, p_c, z, R, 0.01).translation, self._workspace) and
                min(self._clear.distance(self._touch(f, p_c, z, R, d)) for d in (0.0, 0.01)) >= self.clearance]
        if travel <= 0.0 or len(down) < 2:
            return down[0] if down else None
        return next((k for k in down if self._clear.path_distance(
            self._touch(f, p_c, z, self._hands(f)[k]),
            self._touch(f, p_c, z, self._hands(f)[k], -travel), step=0.02) >= self.push_clearance), down[0])

    @staticmethod
    def _faces(X: pin.SE3, ext: np.ndarray, center_O) -> list[dict]:
        """The object's vertical faces: outward normal n, tangent t, centre c (2-D), half-length b
        and height h."""
        # Per push tick: in floats, three arrays built at the end (numpy's fancy indexing and
        # reductions cost more than the arithmetic on these few numbers).
        R = X.rotation.tolist()
        cx, cy, _ = X.act(np.asarray(center_O, dtype=float)).tolist()
        up = max(range(3), key=lambda k: abs(R[2][k]))        # the first largest, as np.argmax
        i, j = [k for k in range(3) if k != up]
        normals, centres, half = [], [], []
        for a, b in ((i, j), (j, i)):
            x, y = R[0][a], R[1][a]
            norm = math.sqrt(x * x + y * y)
            for sign in (1.0, -1.0):
                nx, ny = sign * x / norm, sign * y / norm
                normals.append((nx, ny))
                centres.append((cx + 0.5 * ext[a] * nx, cy + 0.5 * ext[a] * ny))
                half.append(0.5 * ext[b])
        N, C = np.array(normals), np.array(centres)
        T = np.array([(-ny, nx) for nx, ny in normals])
        h = float(ext[up])
        return [{"n": N[k], "t": T[k], "c": C[k], "b": float(half[k]), "h": h} for k in range(4)]

    def _recontact(self, io, task: Task, X: pin.SE3, f: dict, p_c, z, R) -> Coroutine:
        """Over the top of the object to a point a few cm out from the face, then down beside it,
        along a path the clearance check finds free. Returns whether the fingers got down there
        (False, without moving, if no standoff is free all the way down)."""
        top = top_height(X, task.scene.object)
        high = top + 0.04
        # Pre-contact standoff: 4 cm out from the face, less where an obstacle or the wall is
        # closer; the descent to it must be clear all the way down.
        pre = next((P for d in (0.04, 0.03, 0.02, 0.012) for P in [self._touch(f, p_c, z, R, d)]
                    if in_reach(P.translation, task.workspace) and self._clear.path_distance(pin.SE3(R, np.append(P.translation[:2], high)), P)
                    >= self.clearance), None)
        if pre is None:
            return False
        high = yield from self._traverse(io, task, X, R, pre.translation[:2], high)
        if not (yield from self._clear_descent(io, pin.SE3(R, np.append(pre.translation[:2], high)), pre)):
            return False
        if not (yield from descend(io, pre, self._clear, q_null=self._posture)):
            return False
        yield from servo(io, pin.SE3(R, np.append(p_c + 0.005 * f["n"], z)), tol=0.006, speed=0.1,
              max_time=0.2, q_null=self._posture)
        # Blocked: the fingers (or the hand above them) came to rest on the wall or an obstacle
        # instead of beside the face.
        p_E = io.robot_state().X_WE.translation
        d = p_E[:2] - p_c
        return p_E[2] < z + 0.015 and float(np.linalg.norm(d)) < 0.03 and abs(float(d @ f["t"])) < self.land_tol

    def _give_up_face(self, io, task: Task, X: pin.SE3, f: dict, u, dist: float, t0: float, face: int,
                      blocked: set, progress: Progress):
        """Face `face` cannot be pushed on: drag the object off by its top where that helps
        (`_recover`). Returns (drag, face, cmd, blocked, blocked_at): a drag clears the blocked faces
        and restarts the stall clock; without one the face stays blocked until the object has moved."""
        drag = yield from self._recover(io, task, X, f, u, dist, t0)
        if drag is not None:
            progress.since = io.time()
            return drag, None, None, set(), X.translation[:2].copy()
        return drag, None, None, blocked | {face}, X.translation[:2].copy()

    def _recover(self, io, task: Task, X: pin.SE3, f: dict, u, dist: float, t0: float) -> Coroutine:
        """Face f has no room to be pushed (no hand fits beside it, or the push ran the hand up to a
        fixture): if f is the face that pushes toward G_i, drag the object from the top instead
        (`_drag`, at most `max_drags` times). Whether the drag ended in G_i; None if no drag."""
        if u is None or float(-f["n"] @ u) < self.drag_align or dist < self.margin * task.goal.pos_tol \
                or self._drags >= self.max_drags:
            return None
        self._drags += 1
        out = yield from self._drag(io, task, X, t0)
        return None if out is None else out.success

    def _drag(self, io, task: Task, X: pin.SE3, t0: float) -> Coroutine:
        """Recovery when the face that pushes toward G_i has no room beside it (the object within a
        hand's width of the wall or an obstacle, G_i away from it): a top contact needs no room
        beside a face, so press on the top face and drag the object toward G_i as the pull does
        (`PullPolicy`). The hand orientation is the one the clearance check finds free over the
        top and along the drag. The pull's outcome, or None if no orientation is free (or too
        little time is left)."""
        left = task.time_limit - (io.time() - t0)
        if left < self.drag_min_s:
            return None
        obj = task.scene.object
        top = top_height(X, obj)
        c = X.act(np.asarray(obj.center_O, dtype=float))[:2]
        shift = np.append(task.goal.X.translation[:2] - X.translation[:2], 0.0)
        best, best_d = None, -np.inf
        faces = self._faces(X, np.asarray(obj.extents, dtype=float), obj.center_O)
        for f in (faces[0], faces[2]):
            R = hand_down(f["n"])
            start = pin.SE3(R, np.append(c, top))
            d = min(self._clear.distance(pin.SE3(R, np.append(c, top + 0.02))),
                    self._clear.path_distance(start, pin.SE3(R, start.translation + shift), step=0.02))
            if d > best_d:
                best, best_d = R, d
        if best_d < self.clearance:
            return None
        # best or best turned a half turn (the same hand): the one joint 7 can turn to, as for a
        # re-contact. A turn past its limit leaves the rest of the arm to take up the wrist's
        # error: it swept the hand down sideways onto an obstacle (61.8 N).
        tcp = io.robot_state()
        best = nearest_hand_yaw(best, tcp.X_WE.rotation, float(tcp.q[6]), self._q7_range)
        high = yield from self._traverse(io, task, X, best, c, top + 0.04)
        down = pin.SE3(best, np.append(c, top + 0.01))
        if not (yield from self._clear_descent(io, pin.SE3(best, np.append(c, high)), down)):
            return None
        yield from servo(io, down, tol=0.006, speed=0.2, max_time=0.5,
              q_null=self._posture)
        sub = replace(task, robot_q=np.append(self._posture, 0.0), time_limit=min(left, self.drag_s))
        # the drag watches the hand as the push does: the object may stop short of G_i (against
        # an obstacle or the wall) while the hand slides on toward it (the wall at 90 N)
        return (yield from PullPolicy(clearance=self.push_clearance).run(io, sub))

    def _clear_descent(self, io, hover: pin.SE3, X_to: pin.SE3) -> Coroutine:
        """Settle at `hover` (the traverse's servos may end 1.5 cm off it, lagging their turn: a
        hand body came down on an obstacle so, 1.8 cm of clearance checked at the hover pose),
        then: is the straight path from where the hand really is down to X_to clear, by
        `clearance` plus how far the hand stayed off `hover`? A hand that cannot get to its target
        does not follow the line down either (an arm at its limits stayed 3.7 cm off and came down
        on the wall at 107 N)."""
        yield from servo(io, hover, tol=0.003, speed=0.2, max_time=1.0, q_null=self._posture)
        X = io.robot_state().X_WE
        off = float(np.linalg.norm(X.translation - hover.translation))
        return self._clear.path_distance(X, X_to) >= self.clearance + off

    def _traverse(self, io, task: Task, X: pin.SE3, R, xy, high: float) -> Coroutine:
        """Up to `high` (or higher, until clear of every fixture), turned to R, and across to
        hover over `xy`; the hover height."""
        tcp = io.robot_state().X_WE
        if tcp.translation[2] < high:
            yield from servo(io, pin.SE3(tcp.rotation, np.append(tcp.translation[:2], high)), tol=0.02,
                             speed=0.3, max_time=0.3, q_null=self._posture)
        # From far away (the first contact, or the arm far from the new face), joint space to a
        # posture hovering over the object: long Cartesian moves can stretch the arm into its joint
        # limits.
        far = np.linalg.norm(xy - tcp.translation[:2]) > 0.15 or self._first
        self._first = False
        if far and task.posture_at is not None:
            q = task.posture_at(X)
            # A joint-space line is not a straight TCP path: from a hand just lifted off the
            # ground beside the object it swept the hand into an obstacle (retrieval, 50 N). Only
            # along a line the hand clears the fixtures on; the posture task follows the arm
            # (the null space pulling toward a posture the arm never moved to swung an FR3 round
            # its base).
            if q is not None and self._clear.joint_line_clear(io.robot_state().q, q, self.traverse_clearance):
                self._posture = q
                yield from move_joints(io, q, speed=2.0)
        tcp = io.robot_state().X_WE
        high = max(high, tcp.translation[2])
        # The traverse: the hand turns first, where it is, then crosses (a turn while crossing
        # sweeps the hand out sideways), as high as it takes to clear every fixture.
        while high < self._clear.top + 0.08 and min(self._clear.path_distance(
                pin.SE3(tcp.rotation, np.append(tcp.translation[:2], high)),
                pin.SE3(R, np.append(tcp.translation[:2], high))), self._clear.path_distance(
                pin.SE3(R, np.append(tcp.translation[:2], high)),
                pin.SE3(R, np.append(xy, high)))) < self.traverse_clearance:
            high += 0.02
        if tcp.translation[2] < high - 0.01:
            yield from servo(io, pin.SE3(tcp.rotation, np.append(tcp.translation[:2], high)), tol=0.02,
                             speed=0.3, max_time=0.3, q_null=self._posture)
        yield from servo(io, pin.SE3(R, np.append(tcp.translation[:2], high)), tol=0.015, speed=0.4,
                         max_time=0.3, q_null=self._posture)
        yield from servo(io, pin.SE3(R, np.append(xy, high)), tol=0.015, speed=0.4, max_time=0.3,
                         q_null=self._posture)
        return high


#: The push policies by name: this file's designed one (the baseline), the learned one
#: (`push_learned.py`, a PPO network: by default the shipped policies/push.npz).
PUSH_KINDS = ("designed", "learned")


def push_policy(kind: str = "designed", network=None) -> CoroutinePolicy:
    """The push primitive's policy factory: `kind` one of PUSH_KINDS; `network`: the learned push's
    network file (or a loaded `push_policy.PushNetwork`; None: the shipped one)."""
    if kind == "learned":
        from .push_learned import LearnedPushPolicy
        return LearnedPushPolicy(network)
    if kind == "designed":
        return PushPolicy()
    raise ValueError(f"push policy {kind!r} is not available (available: {', '.join(PUSH_KINDS)})")


PUSH = Primitive(
    name="push",
    object_env=("ground",),
    robot_object=None,
    policy=push_policy,
    description="Push from the side; the policy chooses its own contact",
    # The designed push is slow near walls and obstacles (it re-contacts carefully) but keeps
    # progressing: 30 s ended 2-4 cm short in a third of avoidance runs.
    time_limit=60.0,
)
