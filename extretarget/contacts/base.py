"""The shape every contact requirement (paper Sec. IV-B) shares.

One requirement, one file, mink/pink style: a small class with a residual (and its Jacobian where
cheap) that a solver composes. Object-environment requirements σ^x act on the object pose X_WO;
robot-object requirements σ^q act on the robot configuration q given X_WO.

Constraint convention (SciPy SLSQP): ``eq(...) == 0`` and ``ineq(...) >= 0``, in metres (or
radians for angles). ``report(...)`` gives the human-readable residuals written to the plan
(``<name>_mm`` / ``<name>_deg``); every residual there is a violation magnitude, 0 when satisfied.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import pinocchio as pin

#: Tolerances a satisfied requirement must meet (the acceptance: 1 mm and 1 deg).
POS_TOL = 1e-3
ANGLE_TOL = np.deg2rad(1.0)


class ObjectRequirement(Protocol):
    """σ^x: a requirement on the object pose alone."""

    name: str

    def eq(self, X_WO: pin.SE3) -> np.ndarray: ...

    def ineq(self, X_WO: pin.SE3) -> np.ndarray: ...

    def report(self, X_WO: pin.SE3) -> dict[str, float]: ...


class RobotRequirement(Protocol):
    """σ^q: a requirement on the robot configuration x (7 arm joints + gripper width) given X_WO.

    Built for one object pose on a `robot.RobotWorld`; evaluated on that world after
    ``world.update(x)``. ``eq``/``ineq`` return (values (m,), Jacobian (m, 8) w.r.t. x).
    """

    name: str

    def eq(self, world) -> tuple[np.ndarray, np.ndarray]: ...

    def ineq(self, world) -> tuple[np.ndarray, np.ndarray]: ...

    def report(self, world) -> dict[str, float]: ...
