"""retarget_q (paper Sec. IV-C): a robot configuration in σ^q given the object pose.

API (stable; the plan builder calls it)::

    ik = RobotIK(scene)                      # once per Scene: model, collision world
    r = ik.solve("antipodal" | "top" | "grasp", X_WO, seed=0, q_seed=None)
    r.q             # (8,) 7 arm joints (rad) + gripper width (m)
    r.success       # every residual within 1 mm / 1 deg, joint limits, no penetration
    r.residuals     # {"<requirement>_mm" | "<requirement>_deg": violation}, incl. collision_free_mm
    r.failed        # None, or the name of the requirement violated most ("grasp", "collision_free", ...)
    r.best_residual # the smallest max-violation reached over all attempts (mm or deg)
    r.solve_ms, r.restarts, r.message
    a = ik.approach(r.q, X_WO, distance=0.07)   # pre-contact waypoint, same QResult shape
    ik.check("antipodal", q, X_WO)              # residuals of a given configuration

Residual keys: ``top_mm/top_deg``, ``antipodal_mm/antipodal_deg``, ``grasp_mm/grasp_deg`` (the
requirement), ``collision_free_mm`` (deepest penetration), ``joint_limits_deg/joint_limits_mm``.
What each requirement means is in its file under `extretarget/contacts/`. Conventions the
controllers rely on: `top` returns the gripper closed with the fingertips 0-10 mm above the top-face
centre (the pull descends the rest); `antipodal` returns the fingers touching the object's
robot-facing side; `grasp` returns the hand AT grasp depth with the gripper open to the short
extent + 10 mm (closing it grasps; `approach` gives the pre-grasp waypoint straight above).

Method (what the IK speed probe found fast, ik-speed-notes.md):

1. the requirement computes a target hand pose geometrically (contact point, wall normal, hand
   down) and the gripper width;
2. damped least-squares IK on the 7 arm joints toward it (Pinocchio, analytic Jacobians), from the
   scene's ``robot.home_q`` (or ``q_seed``);
3. if that warm start already satisfies every constraint it is the answer; else up to
   NEWTON_STEPS minimum-norm Newton steps on the equality constraints (the antipodal fingertip
   distances, usually 1-2 steps) if that makes it feasible; otherwise SciPy SLSQP over the 7 arm
   joints + width with all constraints (the requirement, collision-freedom against environment
   and object, joint limits as bounds) and a small pull toward the warm start;
4. on failure, seeded restarts (``np.random.default_rng(seed)``): the other hand yaw where the
   requirement allows it, then perturbed seeds; at most MAX_RESTARTS, each SLSQP run capped at
   MAX_ITER iterations, so an infeasible problem returns in well under 0.2 s.

Never raises on an infeasible problem: ``success=False`` with ``failed`` naming the requirement.
An unknown requirement name raises ValueError.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from scipy.linalg import lapack
from scipy.optimize import minimize

from ..contacts.antipodal import Antipodal
from ..contacts.base import ANGLE_TOL, POS_TOL
from ..contacts.collision_free import CollisionFree
from ..contacts.grasp import Grasp
from ..contacts.joint_limits import JointLimits
from ..contacts.top import Top
from ..formats import Scene
from ..robot import ARM_DOF, NX, pin_q

MAX_RESTARTS = 3
MAX_ITER = 25
DLS_ITERS = 60
NEWTON_STEPS = 3
DLS_DAMPING = 1e-3
RESTART_SIGMA = 0.3          # rad, perturbation of the arm seed on restarts
SEED_WIDTH = 0.04
# The warm start is accepted as it is when it meets the constraints this tightly (m or rad).
FEAS_TOL = 1e-5

REQUIREMENTS = ("top", "antipodal", "grasp")


@dataclass
class QResult:
    q: np.ndarray
    success: bool
    residuals: dict[str, float]
    solve_ms: float
    restarts: int
    failed: str | None
    best_residual: float
    message: str = ""
    requirement: str = ""
    attempts: list[str] = field(default_factory=list, repr=False)


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.linalg.solve for the small systems of the solver loops, through the same LAPACK routine
    (dgesv) called directly: numpy's wrapper costs ~10 us per 6x6 solve, dgesv ~2 us."""
    _, _, x, info = lapack.dgesv(A, b)
    if info:
        raise np.linalg.LinAlgError("Singular matrix")
    return x


def _violation(residuals: dict[str, float]) -> tuple[float, str | None]:
    """Largest residual in tolerance units (1 = 1 mm or 1 deg) and the requirement it belongs to."""
    worst, name = 0.0, None
    for key, v in residuals.items():
        tol = POS_TOL * 1e3 if key.endswith("_mm") else np.degrees(ANGLE_TOL)
        if v / tol > worst:
            worst, name = v / tol, key.rsplit("_", 1)[0]
    return worst, name


class PoseTarget:
    """The TCP at a given pose (the approach waypoint); rotation as three axis orthogonalities."""

    name = "approach"
    flippable = False

    def __init__(self, X_WT: pin.SE3):
        self.X = X_WT

    def target(self, flip=False):
        return self.X, None

    def eq(self, world):
        t = world.robot.tcp
        R = self.X.rotation
        J = world.frame_jacobian(t)
        a, ga = world.axis_dot(t, 0, R[:, 1])
        b, gb = world.axis_dot(t, 0, R[:, 2])
        c, gc = world.axis_dot(t, 1, R[:, 2])
        return (np.concatenate([world.position(t) - self.X.translation, (a, b, c)]),
                np.vstack([J[:3], ga, gb, gc]))

    def ineq(self, world):
        return np.zeros(0), np.zeros((0, NX))

    def report(self, world):
        X = world.pose(world.robot.tcp)
        return {"approach_mm": 1e3 * float(np.linalg.norm(X.translation - self.X.translation)),
                "approach_deg": float(np.degrees(np.linalg.norm(
                    pin.log3(self.X.rotation.T @ X.rotation))))}


class RobotIK:
    """retarget_q for one Scene (see the module docstring)."""

    def __init__(self, scene: Scene, max_restarts: int = MAX_RESTARTS, max_iter: int = MAX_ITER):
        self.scene = scene
        self.world = scene.robot_world()
        self.limits = JointLimits(self.world)
        self.home = np.r_[np.clip(scene.robot.home_q, self.world.lower[:ARM_DOF],
                                  self.world.upper[:ARM_DOF]), SEED_WIDTH]
        self.max_restarts = max_restarts
        self.max_iter = max_iter
        self._bounds = self.limits.bounds

    # ------------------------------------------------------------------ public
    def requirement(self, name: str, X_WO: pin.SE3):
        """The σ^q requirement object for the object at X_WO (also sets the world's object pose)."""
        self.world.set_object_pose(X_WO)
        if name == "top":
            return Top(self.world)
        if name == "antipodal":
            if self.scene.wall is None:
                raise ValueError("antipodal needs a wall in the scene (its normal sets the cone)")
            return Antipodal(self.world, self.scene.wall.normal_W)
        if name == "grasp":
            return Grasp(self.world)
        raise ValueError(f"unknown robot-object requirement {name!r} (known: {', '.join(REQUIREMENTS)})")

    def solve(self, requirement: str, X_WO: pin.SE3, seed: int = 0, q_seed=None) -> QResult:
        t0 = time.perf_counter()
        req = self.requirement(requirement, X_WO)
        start = self._seed_x(q_seed)
        if getattr(req, "infeasible", None):
            self.world.update(start)
            res = self._residuals([req])
            return QResult(q=start, success=False, residuals=res,
                           solve_ms=1e3 * (time.perf_counter() - t0), restarts=0,
                           failed=req.name, best_residual=_violation(res)[0],
                           message=f"{req.name}: {req.infeasible}", requirement=requirement)
        return self._run(req, self._collision(req), start, seed, t0)

    def approach(self, q, X_WO: pin.SE3, distance: float = 0.07, seed: int = 0) -> QResult:
        """A configuration with the TCP `distance` m back from the contact configuration q.

        The retreat follows the official code's ray from the object's bounding-box centre through
        the pad midpoint (straight up for `top`/`grasp`, along the wall normal for `antipodal`); the
        hand keeps its orientation and width, and the whole robot must be clear of everything,
        the object included.
        """
        t0 = time.perf_counter()
        x = self._seed_x(q)
        self.world.set_object_pose(X_WO)
        self.world.update(x)
        m, _ = self.world.pad_midpoint()
        ray = m - self.world.object_center_W()
        ray /= np.linalg.norm(ray)
        X_T = self.world.pose(self.world.robot.tcp).copy()
        X_T.translation = X_T.translation + distance * ray
        return self._run(PoseTarget(X_T), CollisionFree(self.world), x, seed, t0)

    def check(self, requirement: str, q, X_WO: pin.SE3) -> dict[str, float]:
        """Residuals (mm / deg violations) of configuration q for the requirement at X_WO."""
        req = self.requirement(requirement, X_WO)
        self.world.update(self._seed_x(q))
        return self._residuals([req, self._collision(req)])

    # ------------------------------------------------------------------ internals
    def _seed_x(self, q) -> np.ndarray:
        if q is None:
            return self.home.copy()
        q = np.asarray(q, dtype=float)
        if q.shape not in ((ARM_DOF,), (NX,)):
            raise ValueError(f"q must have 7 (arm) or 8 (arm + width) entries, got {q.shape}")
        return q.copy() if q.shape == (NX,) else np.r_[q, SEED_WIDTH]

    def _collision(self, req) -> CollisionFree:
        """Collision-freedom except the finger-object pairs the requirement itself sets (contact)."""
        return CollisionFree(self.world, exclude=getattr(req, "contact_pairs", ()))

    def _residuals(self, reqs) -> dict[str, float]:
        out = {}
        for r in (*reqs, self.limits):
            out.update(r.report(self.world))
        return out

    def _run(self, req, collision, start: np.ndarray, seed: int, t0: float) -> QResult:
        rng = np.random.default_rng(seed)
        reqs = (req, collision)
        best = None
        attempts = []
        n_attempts = 1 + self.max_restarts
        for k in range(n_attempts):
            flip = bool(req.flippable and k % 2 == 1)
            x0 = start.copy()
            if k >= (2 if req.flippable else 1):
                x0[:ARM_DOF] += rng.normal(0.0, RESTART_SIGMA, ARM_DOF)
                x0 = np.clip(x0, self.world.lower, self.world.upper)
            X_T, width = req.target(flip=flip)
            if width is not None:
                x0[7] = width
            x_ws = self._dls(X_T, x0)
            x, how = self._polish(reqs, x_ws)
            self.world.update(x)
            res = self._residuals(reqs)
            viol, name = _violation(res)
            attempts.append(f"{how}{' flipped' if flip else ''}: {viol:.3g}")
            if best is None or viol < best[0]:
                best = (viol, name, x, res)
            if viol <= 1.0:
                break
        viol, name, x, res = best
        ok = viol <= 1.0
        msg = ""
        if not ok:
            msg = (f"{name}: could not be met (smallest max residual {viol:.3g} mm/deg after "
                   f"{len(attempts)} attempts)")
            if name == collision.name:
                self.world.update(x)
                pair, d = collision.worst_pair(self.world)
                msg += f"; deepest penetration {pair} {-d * 1e3:.1f} mm"
        return QResult(q=x, success=ok, residuals=res, solve_ms=1e3 * (time.perf_counter() - t0),
                       restarts=len(attempts) - 1, failed=None if ok else name,
                       best_residual=float(viol), message=msg, requirement=req.name,
                       attempts=attempts)

    def _dls(self, X_T: pin.SE3, x0: np.ndarray) -> np.ndarray:
        """Damped least-squares IK of the TCP toward X_T over the 7 arm joints (width fixed)."""
        model, data, tcp = self.world.model, self.world.data, self.world.robot.tcp
        q = pin_q(x0)
        lo, hi = self.world.lower[:ARM_DOF], self.world.upper[:ARM_DOF]
        damp = DLS_DAMPING * np.eye(6)
        for _ in range(DLS_ITERS):
            pin.computeJointJacobians(model, data, q)      # also the forward kinematics
            iMd = pin.updateFramePlacement(model, data, tcp).actInv(X_T)
            err = pin.log6(iMd).vector
            if err @ err < 1e-14:
                break
            J = -pin.Jlog6(iMd.inverse()) @ pin.getFrameJacobian(model, data, tcp,
                                                                 pin.LOCAL)[:, :ARM_DOF]
            v = -J.T @ _solve(J @ J.T + damp, err)
            nv = np.linalg.norm(v)
            if nv > 0.5:
                v *= 0.5 / nv
            q[:ARM_DOF] = np.clip(q[:ARM_DOF] + v, lo, hi)
        x = x0.copy()
        x[:ARM_DOF] = q[:ARM_DOF]
        return x

    def _polish(self, reqs, x_ws: np.ndarray) -> tuple[np.ndarray, str]:
        """The warm start if it is feasible, else Newton steps on the equalities, else SLSQP."""
        world = self.world
        cache = {}

        def evaluate(x):
            key = x.tobytes()
            if key not in cache:
                world.update(x)
                e = [r.eq(world) for r in reqs]
                i = [r.ineq(world) for r in reqs]
                cache.clear()
                cache[key] = (np.concatenate([v for v, _ in e]), np.vstack([J for _, J in e]),
                              np.concatenate([v for v, _ in i]), np.vstack([J for _, J in i]))
            return cache[key]

        def feasible(e, g):
            return ((e.size == 0 or np.abs(e).max() <= FEAS_TOL) and
                    (g.size == 0 or g.min() >= -FEAS_TOL))

        # a few minimum-norm Newton steps on the equalities alone (e.g. the fingertip-object
        # distances of `antipodal`); often enough, and much cheaper than an SLSQP run
        x = x_ws
        for it in range(NEWTON_STEPS + 1):
            e, Je, g, _ = evaluate(x)
            if feasible(e, g):
                return x, "warm start" if it == 0 else f"newton {it}"
            if it == NEWTON_STEPS or e.size == 0 or np.abs(e).max() <= FEAS_TOL:
                break
            x = np.clip(x - Je.T @ _solve(Je @ Je.T + 1e-12 * np.eye(len(e)), e),
                        world.lower, world.upper)

        def objective(x):
            d = x - x_ws
            return 0.5 * float(d @ d), d

        constraints = [{"type": "ineq", "fun": lambda x: evaluate(x)[2],
                        "jac": lambda x: evaluate(x)[3]}]
        if e.size:
            constraints.append({"type": "eq", "fun": lambda x: evaluate(x)[0],
                                "jac": lambda x: evaluate(x)[1]})
        sol = minimize(objective, x_ws, jac=True, method="SLSQP", bounds=self._bounds,
                       constraints=constraints,
                       options={"maxiter": self.max_iter, "ftol": 1e-10})
        return np.clip(sol.x, world.lower, world.upper), f"slsqp {sol.nit} it"
