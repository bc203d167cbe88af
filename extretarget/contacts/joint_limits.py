"""Joint limits: the 7 arm joints within their operating range (`robot.operating_limits`: inside
the URDF limits by a margin), the gripper width within 0..0.08 m."""

from __future__ import annotations

import numpy as np

from ..robot import NX


class JointLimits:
    name = "joint_limits"

    def __init__(self, world):
        self.lower, self.upper = world.lower, world.upper
        self._J = np.vstack([np.eye(NX), -np.eye(NX)])

    @property
    def bounds(self) -> list[tuple[float, float]]:
        return list(zip(self.lower, self.upper))

    def eq(self, world) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros(0), np.zeros((0, NX))

    def ineq(self, world) -> tuple[np.ndarray, np.ndarray]:
        return np.concatenate([world.x - self.lower, self.upper - world.x]), self._J

    def report(self, world) -> dict[str, float]:
        over = np.maximum(0.0, np.maximum(self.lower - world.x, world.x - self.upper))
        return {"joint_limits_deg": float(np.degrees(over[:7].max())),
                "joint_limits_mm": float(over[7]) * 1e3}
