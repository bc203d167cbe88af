"""retarget_x (paper Sec. IV-C, Eq. retarget_x): the object pose closest to the remapped guess that
satisfies σ_i^x ∩ σ_{i+1}^x.

    min_x ‖p(x) − p̃‖²   s.t.  x ∈ σ_i^x ∩ σ_{i+1}^x,  x clear of the environment

This is the paper's objective (the authors' pivot code drops it and relies on the initial guess).
Every σ^x of the primitive library contains `ground`, so we solve on the ground: the resting face is
the one facing most nearly down at the guess, and the pose is (x, y, yaw) on that face. With the
`wall`, the contact edge is the paper's vertex rule applied at the guess; aligning it with the wall
and projecting the guess onto the admissible line is the exact optimum, found in closed form. Only
when that point is not clear of the environment (an obstacle at the wall, a wall end) does SciPy's
SLSQP take over from it, with analytic gradients of the coal distances and seeded restarts.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import pinocchio as pin
from scipy.optimize import minimize

from .. import geometry
from ..contacts.base import ANGLE_TOL, POS_TOL
from ..contacts.clearance import PENETRATION_TOL, Clearance
from ..contacts.ground import Ground
from ..contacts.wall import Wall
from ..formats import ObjectSpec, Scene

#: Weight of the yaw change in the objective (m² per rad²): 1 rad weighs like 1 cm. Without it the
#: yaw would be undetermined wherever only clearance constrains the pose.
YAW_WEIGHT = 1e-4
MAX_RESTARTS = 3
#: Bounds of (x, y, yaw): the object stays within the Panda's reach from its base.
WORKSPACE = [(-1.0, 1.0), (-1.0, 1.0), (None, None)]
MAX_ITER = 50
_FD_STEP = 1e-7


@dataclass
class XResult:
    X_WO: pin.SE3
    success: bool
    residuals: dict[str, float]
    solve_ms: float
    restarts: int = 0
    failed: str | None = None              # the requirement that could not be met
    worst: float = 0.0                     # its residual (mm or deg)
    requirements: list[str] = field(default_factory=list)


def snap_to_ground(X_guess: pin.SE3, corners_O: np.ndarray) -> pin.SE3:
    """The guess resting on the face that points most nearly down (minimal tilt)."""
    down_components = X_guess.rotation[2, :]                  # world z of each object axis
    k = int(np.argmax(np.abs(down_components)))
    axis_W = X_guess.rotation[:, k] * -np.sign(down_components[k])   # the axis pointing down
    R_align = pin.Quaternion.FromTwoVectors(axis_W, np.array([0.0, 0.0, -1.0])).matrix()   # shortest arc
    R = R_align @ X_guess.rotation
    p = X_guess.translation.copy()
    p[2] = geometry.rest_height(R, corners_O)
    return pin.SE3(R, p)


class _OnGround:
    """Poses (x, y, yaw) on a fixed resting face: X(v) = (R_z(yaw) R_0, [x, y, h])."""

    def __init__(self, X0: pin.SE3):
        self.R0, self.h = X0.rotation, X0.translation[2]

    def pose(self, v: np.ndarray) -> pin.SE3:
        c, s = math.cos(v[2]), math.sin(v[2])
        Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return pin.SE3(Rz @ self.R0, np.array([v[0], v[1], self.h]))

    def vector(self, X: pin.SE3) -> np.ndarray:
        R = X.rotation @ self.R0.T
        return np.array([X.translation[0], X.translation[1], math.atan2(R[1, 0], R[0, 0])])


def _wrap_half_pi(a: float) -> float:
    """An edge direction is defined up to π: the smallest equivalent rotation."""
    return (a + math.pi / 2) % math.pi - math.pi / 2


def align_to_wall(X: pin.SE3, wall: Wall, corners_O: np.ndarray) -> pin.SE3:
    """Closed-form wall contact: turn about z until the contact edge is parallel to the wall, slide
    along the normal onto the bottom edge line, clamp the contact edge within the wall's length."""
    c = geometry.transform_points(X, corners_O[wall.edge])
    e = c[1] - c[0]
    dyaw = _wrap_half_pi(math.atan2(wall.t[1], wall.t[0]) - math.atan2(e[1], e[0]))
    R = pin.utils.rotate("z", dyaw) @ X.rotation
    p = X.translation.copy()
    c = (corners_O[wall.edge] @ R.T) + p
    p -= ((c[0] - wall.p) @ wall.n) * wall.n
    along = (c - wall.p) @ wall.t
    half = 0.5 * wall.wall.length
    p += (max(0.0, -half - along.min()) - max(0.0, along.max() - half)) * wall.t
    return pin.SE3(R, p)


def _satisfied(residuals: dict[str, float]) -> tuple[str | None, float]:
    """The worst violated residual (name, value) against 1 mm / 1 deg, or (None, worst)."""
    worst_name, worst_ratio, worst = None, 0.0, 0.0
    for k, v in residuals.items():
        tol = POS_TOL * 1e3 if k.endswith("_mm") else math.degrees(ANGLE_TOL)
        if v / tol > worst_ratio:
            worst_name, worst_ratio, worst = k, v / tol, v
    return (worst_name if worst_ratio > 1.0 else None), worst


class ObjectIK:
    """retarget_x for one scene and object; the environment geometry is built once."""

    def __init__(self, scene: Scene, obj: ObjectSpec | None = None):
        self.scene = scene
        self.obj = obj or scene.object
        self.corners_O = self.obj.corners_O
        self.ground = Ground(self.corners_O)
        self.clearance = Clearance(scene, self.obj)

    def solve(self, names: Sequence[str], X_guess: pin.SE3, seed: int = 0,
              max_restarts: int = MAX_RESTARTS) -> XResult:
        t0 = time.perf_counter()
        names = list(dict.fromkeys(names))
        if "ground" not in names:
            raise ValueError(f"retarget_x solves on the ground; σ^x {names} lacks 'ground'")
        unknown = set(names) - {"ground", "wall"}
        if unknown:
            raise ValueError(f"no object-environment requirement named {sorted(unknown)}")
        if "wall" in names and self.scene.wall is None:
            return self._result(X_guess, names, t0, 0, {"wall_mm": math.inf}, failed="wall", worst=math.inf)
        X0 = snap_to_ground(X_guess, self.corners_O)
        wall = Wall(self.scene.wall, self.corners_O, X0) if "wall" in names else None
        X1 = align_to_wall(X0, wall, self.corners_O) if wall else self._push_out(X0)
        reqs = [self.ground] + ([wall] if wall else []) + [self.clearance]
        res = self._residuals(reqs, X1)
        if _satisfied(res)[0] is None:
            return self._result(X1, names, t0, 0, res)

        param = _OnGround(X0)
        p_goal = X_guess.translation[:2]
        rng = np.random.default_rng(seed)
        best = None
        starts = [param.vector(X1)] + self._clear_starts(param, X1, wall)
        for attempt in range(max_restarts + 1):
            v0 = starts[attempt] if attempt < len(starts) else starts[0] + rng.normal(0.0, [0.04, 0.04, 0.15])
            v = self._slsqp(param, wall, p_goal, v0)
            X = param.pose(v)
            res = self._residuals(reqs, X)
            failed, worst = _satisfied(res)
            cost = float(np.sum((X.translation[:2] - p_goal) ** 2))
            key = (failed is not None, worst if failed else cost)
            if best is None or key < best[0]:
                best = (key, X, res, failed, worst)
            if failed is None:
                break
        _, X, res, failed, worst = best
        return self._result(X, names, t0, attempt, res, failed=failed, worst=worst)

    # ------------------------------------------------------------------------------ internals
    def _clear_starts(self, param: _OnGround, X: pin.SE3, wall: Wall | None) -> list[np.ndarray]:
        """Starts clear of the environment next to X: the nearest clear slide along the wall (both
        ways) or, without a wall, the push-out. SLSQP from there only has to tighten the fit."""
        if wall is None:
            return [param.vector(self._push_out(X))]
        out = []
        for sign in (1.0, -1.0):
            for s in np.arange(0.02, 0.5, 0.02):
                Y = pin.SE3(X.rotation, X.translation + sign * s * wall.t)
                if np.min(self.clearance.distances(Y)[0]) >= 0.0 and np.min(wall.ineq(Y)) >= 0.0:
                    out.append(param.vector(Y))
                    break
        return sorted(out, key=lambda v: np.linalg.norm(v[:2] - X.translation[:2]))

    def _push_out(self, X: pin.SE3, passes: int = 3) -> pin.SE3:
        """Warm start clear of the environment: slide out of the deepest overlap along its normal."""
        X = X.copy()
        for _ in range(passes if self.clearance.bodies else 0):
            d, normals, _ = self.clearance.distances(X)
            k = int(np.argmin(d))
            n_xy = np.array([normals[k, 0], normals[k, 1], 0.0])
            if d[k] >= 0.0 or np.linalg.norm(n_xy) < 1e-6:
                break
            X.translation += (-d[k] + 0.5 * PENETRATION_TOL) / np.linalg.norm(n_xy) ** 2 * n_xy
        return X

    def _slsqp(self, param: _OnGround, wall: Wall | None, p_goal: np.ndarray, v0: np.ndarray) -> np.ndarray:
        v_yaw0 = v0[2]

        def cost(v):
            d = v[:2] - p_goal
            return d @ d + YAW_WEIGHT * (v[2] - v_yaw0) ** 2

        def cost_jac(v):
            return np.array([2 * (v[0] - p_goal[0]), 2 * (v[1] - p_goal[1]), 2 * YAW_WEIGHT * (v[2] - v_yaw0)])

        constraints = []
        if wall is not None:
            # heights of the contact vertices are fixed by the ground parametrisation
            def wall_eq(v):
                return wall.eq(param.pose(v))[:2]

            def wall_ineq(v):
                return wall.ineq(param.pose(v))

            constraints += [{"type": "eq", "fun": wall_eq, "jac": lambda v: _fd(wall_eq, v)},
                            {"type": "ineq", "fun": wall_ineq, "jac": lambda v: _fd(wall_ineq, v)}]
        if self.clearance.bodies:
            constraints.append({"type": "ineq", "fun": lambda v: self.clearance.ineq(param.pose(v)),
                                "jac": lambda v: self._clearance_jac(param, v)})
        sol = minimize(cost, v0, jac=cost_jac, method="SLSQP", constraints=constraints, bounds=WORKSPACE,
                       options={"maxiter": MAX_ITER, "ftol": 1e-12})
        return sol.x

    def _clearance_jac(self, param: _OnGround, v: np.ndarray) -> np.ndarray:
        """d(distance)/d(x, y, yaw): the normal for translation, the witness lever arm for yaw."""
        X = param.pose(v)
        _, normals, points = self.clearance.distances(X)
        lever = points - X.translation
        dyaw = normals[:, 1] * lever[:, 0] - normals[:, 0] * lever[:, 1]   # n · (ẑ × r)
        return np.column_stack([normals[:, 0], normals[:, 1], dyaw])

    @staticmethod
    def _residuals(reqs, X: pin.SE3) -> dict[str, float]:
        out: dict[str, float] = {}
        for r in reqs:
            out.update(r.report(X))
        return out

    @staticmethod
    def _result(X, names, t0, restarts, residuals, failed=None, worst=0.0) -> XResult:
        if failed is not None:     # a residual key names its requirement: wall_mm -> wall
            failed = "clearance" if failed == "penetration_mm" else failed.split("_")[0]
        return XResult(X_WO=X, success=failed is None, residuals=residuals,
                       solve_ms=(time.perf_counter() - t0) * 1e3, restarts=restarts, failed=failed,
                       worst=worst, requirements=list(names))


def _fd(fun, v: np.ndarray) -> np.ndarray:
    """Forward differences: the box-corner residuals are smooth and cheap (microseconds)."""
    f0 = np.asarray(fun(v))
    J = np.empty((f0.size, v.size))
    for k in range(v.size):
        dv = v.copy()
        dv[k] += _FD_STEP
        J[:, k] = (np.asarray(fun(dv)) - f0) / _FD_STEP
    return J
