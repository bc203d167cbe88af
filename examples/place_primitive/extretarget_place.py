"""place: carry the object the grasp holds to G_i and set it down on the ground (an extretarget plugin).

The paper's claim (Sec. IV-A) taken at its word: to add a primitive, provide its policy π_σ and its
contact configuration σ. This file is both; extretarget finds it through the entry point `place`
of the group `extretarget.primitives` (pyproject.toml).

σ: place starts from the previous primitive's hand contact (`from_previous_contact`: it keeps
holding what the grasp lifted, so the executor neither retreats nor relocates before it and
retarget_q is not asked for its start; σ^q names the contact it keeps, "grasp"). Its goal rests on
the ground: σ^x = ("ground",), all retarget_x needs to put G_i on the ground, clear of the wall and
obstacles.

π_σ (designed, closed loop on the observed object pose, Cartesian impedance, the hand kept pointing
down as the grasp holds it):
  1. the grasp as held: the object in the hand's frame, from the averaged tracker pose;
  2. up to a carry height at which the held object and the fingers pass over every fixture;
  3. across, above G_i, turned about the vertical to G_i's heading;
  4. down to just above resting, where the object is observed again and the hand re-centred
     (the object may have slipped or swung in the fingers on the way);
  5. a slow guarded descent that stops when the observed object touches the ground or the hand
     stalls on it;
  6. open, lift the hand straight up off the object;
  7. success on the averaged observed pose, inside G_i's ε-ball, as the other primitives judge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from extretarget import geometry
from extretarget.hardware import MAX_WIDTH
from extretarget.primitives.base import (PoseFilter, Primitive, Task, gripper_to, hold, observe_mean, retreat,
                                         servo, within)
from extretarget.primitives.hand_clearance import HandClearance
from extretarget.primitives.policy import Coroutine, CoroutinePolicy, Outcome

#: A hand this nearly closed holds nothing (the grasp's own "closed on air" bound), m.
EMPTY_WIDTH = 0.005
#: The held object must hang at least this far above resting for place to start (else it is not
#: held: it lies on the ground), m.
MIN_HELD_HEIGHT = 0.01
#: How far the object may move in the hand's frame between the start and the hover above G_i
#: before the carry counts as having lost it, m.
MAX_SLIP = 0.03


def yaw_between(R_from: np.ndarray, R_to: np.ndarray) -> float:
    """The rotation about world z (rad) that brings R_from closest to R_to: a hand pointing down
    can turn what it holds about the vertical only."""
    D = R_to @ R_from.T
    return math.atan2(D[1, 0] - D[0, 1], D[0, 0] + D[1, 1])


def settled_in_hand(io, tol: float, max_time: float, window: float = 0.2) -> Coroutine:
    """Hold the hand still until the object stops moving in it (its pose in the hand frame, averaged
    over successive `window`s, changes by less than `tol` m), at most `max_time` s; returns the
    last averaged object pose X_WO (the object as held now, at rest or not)."""
    X_WO = yield from observe_mean(io, window)
    X_EO = io.robot_state().X_WE.actInv(X_WO)
    t0 = io.time()
    while io.time() - t0 < max_time:
        X_WO = yield from observe_mean(io, window)
        X_EO_next = io.robot_state().X_WE.actInv(X_WO)
        if np.linalg.norm(X_EO_next.translation - X_EO.translation) < tol:
            break
        X_EO = X_EO_next
    return X_WO


def lowest_below_tcp(X_WE: pin.SE3, X_WO: pin.SE3, corners_O: np.ndarray, finger_points_T: np.ndarray) -> float:
    """How far (m) the lowest point of the held object's box or of the fingers hangs below the TCP."""
    z_obj = float(np.min(geometry.transform_points(X_WO, corners_O)[:, 2]))
    z_fingers = float(np.min(geometry.transform_points(X_WE, finger_points_T)[:, 2]))
    return float(X_WE.translation[2]) - min(z_obj, z_fingers)


@dataclass
class PlacePolicy(CoroutinePolicy):
    clearance: float = 0.03         # m the lowest held point keeps above the highest fixture top
    carry_speed: float = 0.12       # m/s: up, across and down to the hover (gently: see settle)
    settle_tol: float = 0.001       # m the object may move in the hand over a window and be at rest
    settle_time: float = 2.0        # s at most waited for that at the hover
    recentre: int = 6               # re-centring moves at the hover at most
    gain: float = 0.5               # share of the object's horizontal error each of them moves
    centred: float = 0.004          # m: the object this near G_i horizontally needs no move
    hover: float = 0.03             # m above resting where the guarded descent starts
    lower_speed: float = 0.02       # m/s of the guarded descent: slow, the object lands, not drops
    press: float = 0.01             # m the descent may go below resting before it counts as lost
    touch: float = 0.003            # m: the observed lowest corner this near the ground has landed
    stall: float = 0.006            # m the TCP lags its target when the object stands on the ground
    open_margin: float = 0.02       # m wider than held when releasing
    lift: float = 0.08              # m straight up after releasing

    def run(self, io, task: Task) -> Coroutine:
        scene, goal = task.scene, task.goal
        corners = scene.object.corners_O
        # 1. the grasp as held (hand still, averaged tracker frames)
        X_WO = yield from observe_mean(io)
        state = io.robot_state()
        width = state.width
        if width < EMPTY_WIDTH:
            return Outcome(False, f"place: the hand holds nothing (fingers closed to {width * 100:.1f} cm)")
        above_rest = X_WO.translation[2] - geometry.rest_height(X_WO.rotation, corners)
        if above_rest < MIN_HELD_HEIGHT:
            return Outcome(False, f"place: the object is not held (it is {above_rest * 100:.1f} cm above "
                                  f"resting; contact requirement 'grasp')")
        X_EO = state.X_WE.actInv(X_WO)
        clear = HandClearance(scene, width=width)

        def tcp_for(X_WE: pin.SE3, X_EO: pin.SE3) -> pin.SE3:
            """The TCP pose that puts the object held as X_EO resting at G_i's position, turned
            about z to G_i's heading (its tilt in the fingers kept: it lands on its lowest corner
            and settles)."""
            R_held = (X_WE * X_EO).rotation
            R = pin.utils.rotate("z", yaw_between(R_held, goal.X.rotation)) @ R_held
            return pin.SE3(R, np.r_[goal.X.translation[:2], geometry.rest_height(R, corners)]) * X_EO.inverse()

        X_place = tcp_for(state.X_WE, X_EO)
        X_hover = pin.SE3(X_place.rotation, X_place.translation + [0.0, 0.0, self.hover])
        # The way down at G_i is the fingers' around the standing object: a goal beside an obstacle
        # that the object clears may still leave no room for them (retarget_x checks the object only).
        if (d := clear.path_distance(X_hover, X_place)) < 0.0:
            return Outcome(False, f"place: the fingers would hit a fixture ({-d * 1e3:.0f} mm deep) "
                                  f"setting the object down at G_i")

        # 2-3. carry: up, across above G_i, with everything held above the fixtures' tops
        X_WE = state.X_WE
        z_carry = max(X_WE.translation[2], X_hover.translation[2],
                      clear.top + self.clearance + lowest_below_tcp(X_WE, X_WO, corners, clear.finger_points_T))
        up = pin.SE3(X_WE.rotation, np.r_[X_WE.translation[:2], z_carry])
        across = pin.SE3(X_place.rotation, np.r_[X_place.translation[:2], z_carry])
        for name, X in (("up to the carry height", up), ("above G_i", across), ("down to G_i", X_hover)):
            if not (yield from servo(io, X, tol=0.01, speed=self.carry_speed, q_null=task.posture)):
                return Outcome(False, f"place: the hand did not reach {name}")

        # 4. at the hover: let the object come to rest in the fingers, then move the hand toward
        # putting the object over G_i. The object does not follow the hand rigidly: it creeps
        # along the pads after a carry stops, and a sideways move of the hand can slide it by up
        # to twice that move (seen in simulation). So this is a feedback loop on the observed
        # object: each move is `gain` of the error, which converges for any slide factor below
        # 2 / gain, until the object's horizontal error is within `centred`.
        for _ in range(self.recentre):
            X_WO = yield from settled_in_hand(io, self.settle_tol, self.settle_time)
            X_WE = io.robot_state().X_WE
            X_EO_now = X_WE.actInv(X_WO)
            slip = float(np.linalg.norm(X_EO_now.translation - X_EO.translation))
            if slip > MAX_SLIP or io.robot_state().width < EMPTY_WIDTH:
                return Outcome(False, f"place: the object moved {slip * 100:.1f} cm in the hand during "
                                      f"the carry (lost it)", {"slip_m": slip})
            error_xy = goal.X.translation[:2] - X_WO.translation[:2]
            if np.linalg.norm(error_xy) < self.centred:
                break
            X_place = tcp_for(X_WE, X_EO_now)
            step = pin.SE3(X_place.rotation, np.r_[X_WE.translation[:2] + self.gain * error_xy, X_WE.translation[2]])
            yield from servo(io, step, tol=0.002, speed=0.03, max_time=1.0, q_null=task.posture)
        # straight down from where the hand is now: the height and turn as the object is held now
        X_place = tcp_for(X_WE, X_EO_now)
        X_hover = pin.SE3(X_place.rotation, np.r_[io.robot_state().X_WE.translation[:2],
                                                  X_place.translation[2] + self.hover])

        # 5. guarded descent, straight down: the TCP target goes down at lower_speed toward `press`
        # below resting; it stops where the (smoothed) observed object's lowest corner reaches the
        # ground, or where the hand lags its target (the object stands on the ground, holding the
        # hand up)
        seen = PoseFilter()
        z0, t0 = X_hover.translation[2], io.time()
        z_end = X_place.translation[2] - self.press
        xy = X_hover.translation[:2]
        landed = None
        while landed is None:
            z = max(z_end, z0 - self.lower_speed * (io.time() - t0))
            io.command_cartesian(pin.SE3(X_place.rotation, np.r_[xy, z]), q_null=task.posture)
            yield
            bottom = float(np.min(geometry.transform_points(seen(io), corners)[:, 2]))
            lag = io.robot_state().X_WE.translation[2] - z
            if bottom < self.touch:
                landed = "touched"
            elif lag > self.stall:
                landed = "stalled"
            elif z <= z_end and lag < 0.002:
                return Outcome(False, f"place: lowered {self.press * 100:.0f} cm below resting at G_i "
                                      f"and the object is still {bottom * 100:.1f} cm above the ground")
        # hold the hand where it is (not the target below it) while the fingers open
        io.command_cartesian(io.robot_state().X_WE, q_null=task.posture)

        # 6. release and lift the hand straight up, off the object
        yield from gripper_to(io, min(MAX_WIDTH, io.robot_state().width + self.open_margin))
        yield from retreat(io, up=self.lift, q_null=task.posture)
        yield from hold(io, 0.2)          # let the object settle before it is judged

        # 7. judged on the observed pose, as the other primitives are
        X = yield from observe_mean(io)
        pos = float(np.linalg.norm(X.translation - goal.X.translation))
        rot = math.degrees(geometry.rotation_angle(X.rotation, goal.X.rotation))
        detail = {"landed": landed, "pos_err_m": pos, "rot_err_deg": rot}
        if not within(goal, X):
            return Outcome(False, f"place: released {pos * 100:.1f} cm, {rot:.0f} deg from G_i", detail)
        return Outcome(True, None, detail)


PLACE = Primitive(
    name="place",
    object_env=("ground",),
    robot_object="grasp",
    policy=PlacePolicy,
    description="Carry the grasped object to G_i and set it down on the ground",
    time_limit=30.0,                # s: the carry, up to 6 re-centrings of ~1.5 s, down, release
    from_previous_contact=True,
)
