"""pull: Pull from the top: press down on the top face and drag.

Designed controller (Cartesian impedance). From the top contact σ^q (closed fingertips over the top
face centre) it descends until the fingers feel the object, then drags the object toward G_i while
pressing down: the target sits `press` below the contact height, so the impedance presses with
about K * press newtons (22 N) and finger-object friction (0.5 here) beats ground friction (0.25)
times the press plus the weight: mu_f F > mu_g (F + m g). Under model error that may not hold: a
heavier box, more ground friction, slipperier fingers need F > mu_g m g / (mu_f - mu_g), and the
box stayed put while the fingers slid over its top until they lost it. So the pull watches where
the hand presses in the object's frame (hand pose and filtered observed object pose): each time
the hand has slid `slip` over the top face, it presses `press_step` deeper (up to `max_press`)
and goes on from there; under the deepest press, an object that went less than `follow` of the
hand's way toward G_i meanwhile stays put (the pull fails), one that went along is pressed anew
over its trailing side. A tall standing box dragged by its top tips over its leading bottom edge where ground
friction times its height outweighs the lever of press and weight: when the observed box tips
`tip_deg`, the drag lets go until it rocks back, then the fingers press again `regrip_back` nearer
the trailing edge (`regrip`). Pulled off a wall, the hand's clearance from the wall sets how near
the trailing edge the fingers press; an object reaching into the believed wall shows the true one
behind it, and the clearances are taken from there. The press is set by the impedance offset, not
by `contact_force`: a Franka's wrench estimate is biased and noisy at these forces. The drag
is re-aimed every tick from the observed object pose, and the hand turns about the vertical by the
remaining yaw error (the pressed patch carries the object's yaw); toward a fixture close by slowly,
and not on where the hand no longer follows. A G_i against the wall is where
the robot believes the wall is: where the true wall stands nearer, the object stops short against
it, and a drag still aimed into it presses the object on the wall, whose friction then held it
from sliding along (storage under wall error: stuck 1.5 cm short along the wall at 53 N). So an
object near the wall that stops moving toward it for `wall_stall_s` is taken to be against it:
from then on the drag slides it along the wall only, and the wall's normal leaves the stopping
test. Where the true wall stands nearer than believed, G_i lies partly inside it (1.2-1.8 cm under
the realistic wall error: the drag slid the box along the wall until the time ran out): while the
object rests against the wall, the pull locates the wall by it (`SensedWall`: the object's
clearance from the believed wall plane along it, a line) and moves G_i out to the wall found, at
most G_i's tolerance: the contact requirement 'wall' with the wall where the object touched it. The
final check is the whole ball about that G_i, made as well when the time runs out short of the aim
(the object may rest inside G_i all the same). Then it releases upward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .. import geometry
from ..hardware import BLOCKED_TURN, CARTESIAN_STIFFNESS, FIXTURE_MARGIN, FIXTURE_TURN, cartesian_stiffness
from .base import (TOUCH_FORCE, PoseFilter, Primitive, Task, confirmed_in, hold, observe_mean, retreat,
                   servo, top_height)
from .hand_clearance import HandClearance
from .policy import Coroutine, CoroutinePolicy, Outcome
from .sensed_wall import WALL_STALL, WALL_STALL_S, SensedWall, WindowMeans


@dataclass
class PullPolicy(CoroutinePolicy):
    press: float = 0.015            # m below the contact height (force ~ stiffness * press)
    press_step: float = 0.01        # m deeper each time the hand has slid `slip` over the top face
    max_press: float = 0.04         # m: the deepest press (60 N)
    slip: float = 0.02              # m (more than tracker latency and filter lag make it seem)
    # the least share of the hand's way toward G_i an object pressed at the deepest press goes
    # along, or it stays put (under more ground friction and slipperier fingers than modelled,
    # standing boxes went along at 40%: they were failed as stuck 4.6 cm from G_i)
    follow: float = 0.25
    speed: float = 0.05             # m/s drag speed
    tip_deg: float = 4.0            # the object tipping this far off its face: the drag lets go
    regrip_back: float = 0.035      # m toward the trailing edge the hand presses anew after a tip
    regrips: int = 2
    touch_force: float = TOUCH_FORCE  # N: contact detected
    margin: float = 0.5             # stop when the error is this fraction of the G_i tolerances
    min_target_z: float = 0.005     # m, the lowest TCP target of a press
    wall_near: float = 0.02         # m from the believed wall an object may be against the true one
    wall_stall_s: float = WALL_STALL_S  # s without `wall_stall` of motion toward the wall: against it
    wall_stall: float = WALL_STALL      # m
    # m the hand keeps from the wall and the obstacles (coal distances of the hand's hulls,
    # `HandClearance`): no drag target closer is sent (the drag ends), nor a regrip that would pass
    # closer (the fingers press on where they are); every `guard_s` the hand where it is too. The
    # push's drag asks for its `push_clearance`.
    clearance: float = 0.0
    guard_s: float = 0.1
    press_room: float = 0.005       # m more than `clearance` a place to press keeps (tracker error)
    # Presses again (from over the trailing side of the top face) after a drag that lost the top
    # face or left the object outside G_i once let go, while `retry_min_s` of the time limit is left: a standing
    # box dragged along the wall rocked 1 cm back off it when let go, 2.1 cm from G_i.
    retries: int = 1
    retry_min_s: float = 3.0
    stiffness: float = float(CARTESIAN_STIFFNESS[0])
    rot_stiffness: float = 80.0     # Nm/rad: stiffer than free motion, the pressed patch carries the yaw
    turn_rate: float = 0.5          # rad/s the hand turns by the object's yaw error (slower near a fixture)

    def run(self, io, task: Task) -> Coroutine:
        K = cartesian_stiffness(self.stiffness, self.rot_stiffness)
        io.command_gripper(0.0)
        self._clear, self._wall_shift, self._turn_held = HandClearance(task.scene), 0.0, False
        self._wall = None if task.scene.wall is None else SensedWall(task.scene.wall)
        self._deadline = None               # set by the first press: the time limit counts the drags
        for attempt in range(1 + self.retries):
            if attempt and not (yield from self._over_top(io, task)):
                break
            out, again = yield from self._pull(io, task, K)
            if out.success or not again or io.time() > self._deadline - self.retry_min_s:
                break
        return out

    def _over_top(self, io, task: Task) -> Coroutine:
        """Up off the object and over the trailing side of its top face (as it now stands), 4 cm
        above it, for a new press; False (not moving across) where the hand would pass closer than
        `clearance` to a fixture."""
        X = yield from observe_mean(io, 0.3)
        self._wall_behind(task, X)
        top = top_height(X, task.scene.object)
        tcp = io.robot_state().X_WE
        p = self._trailing(task, X, X.act(np.asarray(task.scene.object.center_O, dtype=float)), tcp.rotation)
        high = max(top + 0.04, float(tcp.translation[2]))
        up = pin.SE3(tcp.rotation, np.append(tcp.translation[:2], high))
        over = pin.SE3(tcp.rotation, np.append(p, top + 0.04))
        if min(self._clear.path_distance(tcp, up), self._clear.path_distance(up, over)) < self.clearance:
            return False
        yield from servo(io, up, tol=0.01, speed=0.1, max_time=0.5, q_null=task.posture)
        yield from servo(io, over, tol=0.005, speed=0.1, max_time=0.5, q_null=task.posture)
        return True

    def _pull(self, io, task: Task, K) -> Coroutine:
        """One press and drag: its outcome, and whether pressing again may do better (the hand lost
        the top face, or the object ended outside G_i once let go)."""
        goal = task.goal if self._wall is None else self._wall.goal_at(task.goal, task.scene)
        X_G = goal.X
        X = yield from observe_mean(io, 0.2)
        self._wall_behind(task, X)
        top = top_height(X, task.scene.object)
        tcp = io.robot_state().X_WE
        # Press on the trailing side of the top face: a box dragged by its top tips over its leading
        # bottom edge unless the press's lever from that edge beats ground friction times its height
        # (mu_g (F + m g) h < F x + m g w / 2); pressed at the centre, standing boxes tipped under
        # more ground friction than modelled, over and over.
        z_contact = False
        if tcp.translation[2] < top + 0.02:         # on the top face: over to the trailing side
            z_contact = yield from self.regrip(io, task, self._trailing(task, X, tcp.translation, tcp.rotation), K)
        if z_contact is False:                      # above it, or no clear way there
            z_contact = yield from self._press_down(io, task,
                                         pin.SE3(tcp.rotation, np.append(tcp.translation[:2], top - 0.02)), K)
        if z_contact is None:
            return Outcome(False, "pull: no contact with the top face (contact requirement 'top')"), False
        t0 = io.time()
        if self._deadline is None:
            self._deadline = t0 + task.time_limit
        target = io.robot_state().X_WE.copy()
        depth = self.press
        X_f = PoseFilter()
        p_OE = None                         # where on the top face the hand presses (object frame)
        tipping, speed, regrips = False, self.speed, 0
        lost = 0
        wall = task.scene.wall
        n_W = None if wall is None else wall.normal_W[:2]     # from the wall toward the robot
        against_wall, window = False, WindowMeans(t0)
        guard_at = -np.inf
        while True:
            X = io.observe_object()
            e = X_G.translation[:2] - X.translation[:2]
            if n_W is not None:
                # means over windows of tracker frames: where the object is and its clearance
                # from the believed wall
                moved = window.add(io.time(), np.append(X.translation[:2], task.scene.wall_clearance(X)),
                                   self.wall_stall_s)
                if moved is not None:
                    clear = float(window.last[2])
                    # Not while tipping (the drag stands still then, and the object with it), and
                    # only while the object stays near the wall: latched, a box that rocked back
                    # 2.3 cm off the wall was slid along it there until the time ran out.
                    if not against_wall and not tipping:
                        against_wall = self._stopped_at_wall(task, clear, e, n_W, moved[:2])
                    elif against_wall and clear > self.wall_near:
                        against_wall = False
                    if against_wall:
                        self._wall.add(window.last[:2], clear)
                        goal = self._wall.goal_at(task.goal, task.scene)
                        X_G = goal.X
                        e = X_G.translation[:2] - X.translation[:2]
                if against_wall and e @ n_W < 0.0:
                    e = e - (e @ n_W) * n_W               # along the wall only
            dist = float(np.linalg.norm(e))
            yaw_err = float(pin.log3(X_G.rotation @ X.rotation.T)[2])
            if (dist < self.margin * goal.pos_tol and abs(math.degrees(yaw_err)) < self.margin * goal.rot_tol_deg
                    and not (tipping or lost)):     # a tipping or let-go object is not at rest there
                if (yield from confirmed_in(io, goal, target, K, task.posture)):
                    break
                continue
            if io.time() > self._deadline:
                # out of time, yet maybe inside G_i short of the aim: judged as any other end
                if not (tipping or lost) and (yield from confirmed_in(io, goal, target, K, task.posture)):
                    break
                return Outcome(False, f"pull did not reach G_i in {task.time_limit:.0f} s "
                                      f"({dist * 100:.1f} cm, {math.degrees(yaw_err):.0f} deg left)"), False
            # Contact points flicker for a tick or two; a lost contact is one that stays lost.
            lost = lost + 1 if io.contact_force("object") < 0.5 else 0
            if lost * io.control_dt > 0.3:
                return Outcome(False, "pull: lost the top contact while dragging"), True
            tcp = io.robot_state().X_WE
            if io.time() - guard_at >= self.guard_s:
                guard_at = io.time()
                if self._clear.distance(tcp) < self.clearance:
                    return self._near_fixture(dist), False
            X_smooth = X_f(io)
            p_now = X_smooth.actInv(tcp.translation)
            if p_OE is None:                # and where the object was then
                p_OE, (p_from, h_from) = p_now, _places(X_smooth, tcp)
            # A tall box dragged by its top tips over its leading bottom edge where ground friction
            # times its height outweighs the lever of the press and the weight: stop pulling (the
            # target back at the hand) until it rocks back onto its face, then press again nearer
            # the trailing edge (a longer lever), `regrips` times.
            tilt = geometry.resting_tilt_deg(X_smooth.rotation)
            if tilt > self.tip_deg:
                tipping = True
            elif tipping and tilt < 0.5 * self.tip_deg:
                tipping = False
                if regrips < self.regrips:      # press again nearer the trailing edge
                    regrips += 1
                    X_now = yield from observe_mean(io, 0.2)
                    self._wall_behind(task, X_now)
                    p = self._behind(task, X_now, io.robot_state().X_WE.translation, e / max(dist, 1e-6),
                                     self.regrip_back)
                    z = yield from self.regrip(io, task, p, K)
                    if z is False:              # no clear way there: press on where the hand is
                        p_OE = None
                        continue
                    if z is None:
                        return Outcome(False, "pull: lost the top contact while dragging"), True
                    z_contact, target, p_OE, X_f = z, io.robot_state().X_WE.copy(), None, PoseFilter()
                    continue
                p_OE, (p_from, h_from) = p_now, _places(X_smooth, tcp)
            if not (lost or tipping) and float(np.linalg.norm((p_now - p_OE)[:2])) > self.slip:
                if depth < self.max_press:
                    p_OE, (p_from, h_from) = p_now, _places(X_smooth, tcp)
                    depth = min(depth + self.press_step, self.max_press)
                elif float((X_smooth.translation[:2] - p_from) @ e) < self.follow * float((tcp.translation[:2] - h_from) @ e):
                    # sliding on under the deepest press: the object is stuck, and the hand would
                    # slide on over its top into whatever holds it (a wall at 76 N in retrieval)
                    return Outcome(False, f"pull: the object stays put under the deepest press "
                                          f"({dist * 100:.1f} cm from G_i)"), False
                else:
                    # The object follows, only slower than the hand (standing boxes went on at
                    # 4 cm/s of the drag's 5 while the fingers slid over their tops): press anew
                    # over the trailing side before the fingers slide off the leading edge.
                    p = self._trailing(task, X_smooth, tcp.translation, tcp.rotation)
                    z = yield from self.regrip(io, task, p, K)
                    if z is None:
                        return Outcome(False, "pull: lost the top contact while dragging"), True
                    if z is not False:
                        z_contact, target, X_f = z, io.robot_state().X_WE.copy(), PoseFilter()
                    p_OE = None
                    continue
            step = 0.0 if tipping else min(speed * io.control_dt, dist)
            p = target.translation.copy()
            if tipping:
                p[:2] = tcp.translation[:2]
            p[:2] += step * e / max(dist, 1e-6)
            # Keep the target close to the hand so a stalled object does not wind up a big force.
            lag = p[:2] - tcp.translation[:2]
            if np.linalg.norm(lag) > 0.02:
                p[:2] = tcp.translation[:2] + 0.02 * lag / np.linalg.norm(lag)
            # A press target, not a place: yet never below the ground, where a robot's workspace
            # fence ends (robot-sim refused a drag of a flung box at z = 0).
            # A tipping box is let go of, not only no longer dragged: pressed on at the full depth
            # while tipping, its top edge went on over (96 -> 125 deg and down).
            p[2] = z_contact if tipping else max(z_contact - depth, self.min_target_z)
            target = pin.SE3(self._turned(target.rotation, tcp.rotation, p, yaw_err, io.control_dt), p)
            if self._clear.distance(target) < self.clearance:
                return self._near_fixture(dist), False
            io.command_cartesian(target, stiffness=K, q_null=task.posture)
            yield
        io.command_cartesian(pin.SE3(target.rotation, np.append(target.translation[:2], z_contact)),
                                  stiffness=K, q_null=task.posture)
        yield from hold(io, 0.2)
        yield from retreat(io, up=0.06, q_null=task.posture)
        X = yield from observe_mean(io, 0.3)
        pos = float(np.linalg.norm(X.translation - X_G.translation))
        rot = math.degrees(geometry.rotation_angle(X.rotation, X_G.rotation))
        if not goal.contains(X):
            return Outcome(False, f"pull ended {pos * 100:.1f} cm, {rot:.0f} deg from G_i",
                           {"pos_err": pos, "rot_err_deg": rot}), True
        return Outcome(True, None, {"pos_err": pos, "rot_err_deg": rot}), False

    def _turned(self, R_cmd: np.ndarray, R_WE: np.ndarray, p_W: np.ndarray, yaw_err: float, dt: float) -> np.ndarray:
        """The next commanded hand rotation (at p_W) from the last one, R_cmd: turned by the
        object's yaw error about the vertical at `turn_rate`; where that turn takes the hand closer
        to a fixture within FIXTURE_MARGIN, at FIXTURE_TURN, and no further once the hand (at R_WE)
        lags the command by BLOCKED_TURN: from then on, while so, the command is the hand's own yaw
        (it rests on a fixture nearer than modelled)."""
        def turn(rate: float) -> np.ndarray:
            return geometry.yaw_rotation(float(np.clip(yaw_err, -rate * dt, rate * dt))) @ R_cmd

        R_next = turn(self.turn_rate)
        d_now = self._clear.distance(pin.SE3(R_cmd, p_W))
        if d_now >= FIXTURE_MARGIN or self._clear.distance(pin.SE3(R_next, p_W)) >= d_now:
            self._turn_held = False         # far from fixtures, or turning away from them
            return R_next
        lead = float(pin.log3(R_cmd @ R_WE.T)[2])
        self._turn_held = self._turn_held or abs(lead) > BLOCKED_TURN
        return geometry.yaw_rotation(-lead) @ R_cmd if self._turn_held else turn(FIXTURE_TURN)

    def _wall_behind(self, task: Task, X_WO: pin.SE3) -> None:
        """The hand's clearances from the wall where the object at X_WO (a mean of tracker poses)
        shows it to be, if that is farther than believed: an object reaching into the believed wall
        stands against a wall behind it. (A standing box pulled off a wall tips unless pressed
        behind its centre; a wall believed 7 mm nearer than true kept the fingers on the centre.)"""
        wall = task.scene.wall
        if wall is None:
            return
        inside = round(-float(task.scene.wall_clearance(X_WO)), 3)     # mm: no rebuild on noise
        if inside <= self._wall_shift:
            return
        self._wall_shift = inside
        n = wall.normal_W
        moved = wall.model_copy(update={"x": wall.x - inside * n[0], "y": wall.y - inside * n[1]})
        self._clear = HandClearance(task.scene.model_copy(update={"wall": moved}))

    def _near_fixture(self, dist: float) -> Outcome:
        """The hand came within `clearance` of a fixture, or its next target would: the drag ends
        there (the caller's retreat lifts the hand)."""
        return Outcome(False, f"pull: the hand came close to a fixture ({dist * 100:.1f} cm from G_i)")

    def _stopped_at_wall(self, task: Task, clear: float, e, n_W, moved) -> bool:
        """The drag aims into the wall by no more than G_i's tolerance, the object is near where the
        wall is believed to be (its mean clearance `clear`), and it moved less than `wall_stall`
        toward the wall from one window of tracker poses to the next. (An object stuck farther off
        is not slid along: on a stuck retrieval box the fingers slid over its top into an obstacle.)"""
        into = -float(e @ n_W)
        # the shortfall toward the wall within G_i's tolerance: a wall error, not a stuck object
        if into <= 0.3 * float(np.linalg.norm(e)) or into > task.goal.pos_tol or clear > self.wall_near:
            return False
        return -float(moved @ n_W) < self.wall_stall

    @staticmethod
    def _behind(task: Task, X_WO: pin.SE3, p_W: np.ndarray, drag_W: np.ndarray, back: float) -> np.ndarray:
        """The point `back` m behind p_W against the drag direction, kept 1.5 cm inside the
        catalogue's box (its x, y: a place on the top face)."""
        obj = task.scene.object
        p_O = X_WO.actInv(p_W) - back * (X_WO.rotation.T @ np.append(drag_W, 0.0))
        half = 0.5 * np.asarray(obj.extents, dtype=float) - 0.015
        c_O = np.asarray(obj.center_O, dtype=float)
        return X_WO.act(np.clip(p_O, c_O - np.maximum(half, 0.0), c_O + np.maximum(half, 0.0)))[:2]

    def _trailing(self, task: Task, X_WO: pin.SE3, p_W: np.ndarray, R_WE: np.ndarray) -> np.ndarray:
        """The place on the top face farthest behind p_W against the way to G_i (`_behind`) where
        the hand (at R_WE) pressing at the deepest press keeps `press_room` more than `clearance`
        from the fixtures; the nearer places toward p_W, 1 cm apart, where it does not. (Pulled
        away from a wall, a short box's trailing side lies at the wall: the fingers came down on
        it.)"""
        e = task.goal.X.translation[:2] - X_WO.translation[:2]
        u = e / max(float(np.linalg.norm(e)), 1e-6)
        top = top_height(X_WO, task.scene.object)
        z = max(top - self.max_press, self.min_target_z)
        back = float(max(task.scene.object.extents))
        last = None
        for b in np.arange(back, 0.0, -0.01):
            p = self._behind(task, X_WO, p_W, u, b)
            if last is not None and np.array_equal(p, last):
                continue                # clipped to the same place: checked already
            last = p
            if self._clear.distance(pin.SE3(R_WE, np.append(p, z))) >= self.clearance + self.press_room:
                return p
        return self._behind(task, X_WO, p_W, u, 0.0)

    def regrip(self, io, task: Task, p_W: np.ndarray, K) -> Coroutine:
        """Lift the fingers off the top face, move them over to the place p_W (x, y) on it and
        press again; the new contact height, None if the fingers found no top face, or False (not
        moving) if the hand would pass closer than `clearance` to a fixture on the way."""
        tcp = io.robot_state().X_WE
        lift = pin.SE3(tcp.rotation, np.append(tcp.translation[:2], tcp.translation[2] + 0.01))
        over = pin.SE3(tcp.rotation, np.append(p_W[:2], lift.translation[2]))
        down = pin.SE3(tcp.rotation, np.append(p_W[:2], tcp.translation[2] - 0.03))
        # a regrip once took the hand over the top into an obstacle (20.5 N)
        if min(self._clear.path_distance(tcp, lift), self._clear.path_distance(lift, over, step=0.005),
               self._clear.distance(down)) < self.clearance:
            return False
        yield from servo(io, lift, tol=0.003, speed=0.03, max_time=0.5, stiffness=K, q_null=task.posture)
        yield from servo(io, over, tol=0.003, speed=0.03, max_time=0.5, stiffness=K, q_null=task.posture)
        return (yield from self._press_down(io, task, down, K))

    def _press_down(self, io, task: Task, X_down: pin.SE3, K) -> Coroutine:
        """Down toward X_down until the fingers feel the object: the TCP height of the contact, or
        None if they found none."""
        X_down = pin.SE3(X_down.rotation, np.append(X_down.translation[:2],
                                                    max(float(X_down.translation[2]), self.min_target_z)))
        touched = yield from servo(io, X_down, tol=0.001, speed=0.03, max_time=0.5, stiffness=K, q_null=task.posture,
                        until=lambda s: io.contact_force("object") > self.touch_force)
        if not touched or io.contact_force("object") <= self.touch_force:
            return None
        return float(io.robot_state().X_WE.translation[2])


PULL = Primitive(
    name="pull",
    object_env=("ground",),
    robot_object="top",
    description="Pull from the top: press down on the top face and drag",
    policy=PullPolicy,
)


def _places(X_WO: pin.SE3, X_WE: pin.SE3) -> tuple[np.ndarray, np.ndarray]:
    """The object's and the hand's places on the ground plane, where a stretch of the drag starts
    (the object's way and the hand's from there tell a stuck object from one that goes along)."""
    return X_WO.translation[:2].copy(), X_WE.translation[:2].copy()
