"""Reward and episode end of a push (`Judge`), the same for every push env: the floating effectors
of `learn/env.py` and the arm's gymnasium env (`envs/push.py`). Below both, so the env the learned
push trains on and the ones it was trained on judge a push one way."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..primitives.push_observation import CONTROL_DT, FINGER_RADIUS, Observer, planar, rot2, surface_distance, wrap

EPISODE_STEPS = 100                  # 10 s at the policy's 10 Hz
POS_TOL, ROT_TOL = 0.02, 0.25        # success: the authors' sim tolerance (m, rad)
SETTLE_SPEED, SETTLE_RATE = 0.01, 0.05   # m/s, rad/s: at rest (Judge(settle=True))


class Judge:
    """Reward and episode end of a push (the same for every effector): progress toward the goal
    (position in 10 cm, yaw in 0.4 rad) plus half the progress of the TCP toward the object's
    outline, a small time cost, +10 on success, -5 on failure (object 50 cm off, tipped over, or
    the TCP 30 cm from the object after 3 s). Success is the object inside the goal (`pos_tol` m,
    `rot_tol` rad; default the authors' sim tolerance); with `settle`, inside and at rest (under
    SETTLE_SPEED, SETTLE_RATE), as the push primitive on the arm ends: a policy rewarded for
    passing through the goal learns to pass through it at full speed, and the object slides on out
    of it. The goal is the `observer`'s (its `errors` and the object's half size are used)."""

    def __init__(self, observer: Observer, X_WO: pin.SE3, p_tip: np.ndarray, settle: bool = False,
                 pos_tol: float = POS_TOL, rot_tol: float = ROT_TOL):
        self.observer, self.settle = observer, settle
        self.pos_tol, self.rot_tol = pos_tol, rot_tol
        self.last = self._potential(X_WO, p_tip)
        self.prev = planar(X_WO)          # the last pose (xy, yaw), for `settle`

    def _potential(self, X: pin.SE3, p_tip: np.ndarray) -> tuple[float, float]:
        e, dyaw = self.observer.errors(X)
        p, yaw = planar(X)
        sd = surface_distance(rot2(yaw).T @ (p_tip - p), self.observer.half) - FINGER_RADIUS
        return float(np.linalg.norm(e)) / 0.1 + abs(dyaw) / 0.4, min(max(sd, 0.0), 0.3) / 0.1

    def __call__(self, X: pin.SE3, p_tip: np.ndarray, t: int) -> tuple[float, bool, bool, dict]:
        """(reward, success, failed, info) after control step t, from the true object pose."""
        goal_err, approach = self._potential(X, p_tip)
        reward = (self.last[0] - goal_err) + 0.5 * (self.last[1] - approach) - 0.01
        self.last = (goal_err, approach)
        e, dyaw = self.observer.errors(X)
        success = bool(np.linalg.norm(e) < self.pos_tol and abs(dyaw) < self.rot_tol)
        if self.settle:
            (p, yaw), (p0, yaw0) = planar(X), self.prev
            self.prev = (p, yaw)
            success = success and float(np.linalg.norm(p - p0)) < SETTLE_SPEED * CONTROL_DT and \
                abs(wrap(yaw - yaw0)) < SETTLE_RATE * CONTROL_DT
        failed = bool(np.linalg.norm(e) > 0.5 or X.rotation[2, 2] < 0.9 or (approach >= 3.0 and t > 30))
        if success:
            reward += 10.0
        elif failed:
            reward -= 5.0
        return reward, success, failed, {"success": success, "pos_err": float(np.linalg.norm(e)), "rot_err": abs(dyaw)}
