"""Limits every robot setpoint passes before it may reach the arm (robot.yaml `safety`).

Pure numpy, so the checks are the same whether a `FrankaBackend` streams the setpoints to franky or
the dry run only prints them, and testable without a robot:

- workspace fence: a TCP target outside the box `safety.workspace` (W, m) is refused (`SafetyStop`),
  so it is never sent; for a joint target its TCP (forward kinematics of the robot's own model,
  `robot.robot_model(config.model)`: an FR3 is fenced with FR3 kinematics) is fenced;
- joint-limit margins: a joint target closer than `safety.joint_margin` rad to the robot's joint
  limits is refused; the trackers' joint-limit avoidance works at the same band;
- TCP setpoint speed: the setpoint sent moves toward the commanded one at most `max_tcp_speed` m/s
  (for a joint target, the joint step is scaled so that its TCP moves no faster).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..formats.robot_config import Safety
from ..robot import ArmKinematics


class SafetyStop(RuntimeError):
    """The backend stopped the robot: a refused target, a stale pose, a robot error or an abort.
    `reason` is what the trial JSON records."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


@dataclass
class SafetyLimits:
    safety: Safety
    q_lower: np.ndarray            # (7,) the robot's joint limits, rad
    q_upper: np.ndarray
    kinematics: ArmKinematics      # the robot's own model: the TCP of joint targets

    @property
    def q_lo(self) -> np.ndarray:
        return np.asarray(self.q_lower) + self.safety.joint_margin

    @property
    def q_hi(self) -> np.ndarray:
        return np.asarray(self.q_upper) - self.safety.joint_margin

    def check_tcp(self, p_WE: np.ndarray, what: str = "TCP target") -> None:
        lo, hi = np.asarray(self.safety.workspace.min), np.asarray(self.safety.workspace.max)
        p = np.asarray(p_WE, dtype=float)
        if np.all(p >= lo) and np.all(p <= hi):
            return
        out = np.maximum(lo - p, 0.0) + np.maximum(p - hi, 0.0)
        raise SafetyStop(f"fence: {what} {np.round(p, 3).tolist()} is {np.linalg.norm(out) * 100:.1f} cm "
                         f"outside the workspace {lo.tolist()}..{hi.tolist()} (refused, not sent)")

    def check_joints(self, q, what: str = "joint target") -> None:
        q = np.asarray(q, dtype=float)[:7]
        bad = np.flatnonzero((q < self.q_lo) | (q > self.q_hi))
        if bad.size:
            j = int(bad[0])
            raise SafetyStop(f"joint limits: {what} joint {j + 1} = {q[j]:.3f} rad is within "
                             f"{self.safety.joint_margin:.3f} rad of its limits [{self.q_lower[j]:.3f}, "
                             f"{self.q_upper[j]:.3f}] (refused, not sent)")

    def check_joint_target(self, q) -> None:
        """A joint target: inside the joint margins, and its TCP inside the fence."""
        self.check_joints(q)
        self.check_tcp(self.kinematics.tcp_pose(q).translation, "TCP of the joint target")

    def limit_joint_step(self, q_from, q_to, dt: float) -> float:
        """The fraction (0, 1] of the joint step q_from -> q_to that keeps its TCP under the limit."""
        tcp = self.kinematics.tcp_pose
        return self.limit_step(tcp(q_from).translation, tcp(q_to).translation, dt)

    def limit_step(self, p_from: np.ndarray, p_to: np.ndarray, dt: float) -> float:
        """The fraction (0, 1] of the step p_from -> p_to a setpoint may take in dt s."""
        d = float(np.linalg.norm(np.asarray(p_to) - np.asarray(p_from)))
        v_max = self.safety.max_tcp_speed * dt
        return 1.0 if d <= v_max else v_max / d

    def limit_pose(self, X_from: pin.SE3, X_to: pin.SE3, dt: float) -> tuple[pin.SE3, bool]:
        """The Cartesian setpoint after dt s toward X_to at no more than the TCP speed limit
        (position only: the Cartesian tracker clips its own rotational error); and whether it was
        slowed."""
        s = self.limit_step(X_from.translation, X_to.translation, dt)
        if s >= 1.0:
            return X_to, False
        return pin.SE3(X_to.rotation, X_from.translation + s * (X_to.translation - X_from.translation)), True


__all__ = ["SafetyStop", "SafetyLimits"]
