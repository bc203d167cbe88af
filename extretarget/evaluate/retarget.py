"""Robustness of retargeting over perturbed test scenes, checked independently.

    python -m extretarget.evaluate.retarget --n 100 --seed 0 [--robot fr3]

For each shipped demo/test pair, draws test scenes with the wall at x ∈ [0.65, 0.85] m and yaw ∈
[-20, 20] deg and the object's initial pose moved by up to ±10 cm and turned by up to ±30 deg
(scenes where the object would start inside an obstacle or the wall are redrawn), plans, and checks
every plan with code that shares nothing with the solvers: box-corner geometry for the object-
environment contacts, the URDF's joint limits, and PyBullet's own collision detection for robot
penetration of the environment and the object. A case the default solver fails is rerun with a
much larger search (more restarts, other seeds) and, for a robot contact, PyBullet's own IK from
hundreds of sampled hand poses and postures; if either finds a plan the case is counted as
kinematically feasible and as a failure of the default solver, otherwise as not shown feasible.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin
import pybullet as p

from .. import geometry
from ..contacts.clearance import Clearance
from ..formats import Demo, Plan, Pose, Scene, load_demo, load_scene
from ..examples_data import folder
from ..formats.models import ROBOT_MODELS
from ..retarget.plan import Infeasible, Retargeter

PAIRS = [("avoidance", "avoidance_test"), ("storage", "storage_test"),
         ("grasping_pivot", "grasping_pivot_test"), ("grasping", "grasping_test"),
         ("retrieval", "retrieval_test"), ("grasping_short", "grasping_short_test"),
         ("grasping_oat", "grasping_retarget_test"), ("grasping_salt", "grasping_retarget_test")]
WALL_X = (0.65, 0.85)
WALL_YAW_DEG = (-20.0, 20.0)
OBJECT_DXY = 0.10
OBJECT_DYAW_DEG = 30.0
TOL_MM = 1.0
TOL_DEG = 1.0


def perturb(scene: Scene, rng: np.random.Generator, max_tries: int = 50) -> Scene | None:
    """A random test scene around `scene` (see the module docstring); None if no valid draw."""
    for _ in range(max_tries):
        wall = scene.wall.model_copy(update={"x": float(rng.uniform(*WALL_X)),
                                             "yaw_deg": float(rng.uniform(*WALL_YAW_DEG))})
        # move the start first (against the scene's own wall, so a wall-flush start stays flush),
        # then the wall, carrying a flush start along with it
        s = scene.with_moved_start(rng.uniform(-OBJECT_DXY, OBJECT_DXY, 2),
                                   math.radians(rng.uniform(-OBJECT_DYAW_DEG, OBJECT_DYAW_DEG)))
        flush = s.wall_clearance(s.initial_pose.X) < 0.01
        s = s.model_copy(update={"wall": wall})
        if flush:
            X = s.initial_pose.X
            X.translation -= s.wall_clearance(X) * wall.normal_W
            s = s.model_copy(update={"initial_pose": Pose.from_se3(X)})
        if np.min(Clearance(s, s.object).distances(s.initial_pose.X)[0]) >= -1e-4:
            return s
    return None


def pybullet_ik_oracle(checker: "PyBulletChecker", ik, requirement: str, X_WO: pin.SE3,
                       rng: np.random.Generator, tries: int = 300) -> bool:
    """Independent search for a σ^q configuration: PyBullet's own IK toward target hand poses
    sampled around the requirement's target (depth ±1.5 cm, tilt ±15 deg about the closing axis,
    both hand yaws, random rest postures), each candidate judged by the requirement's residuals."""
    req = ik.requirement(requirement, X_WO)
    tcp, X_TL = checker.tcp_link()
    lo = [checker.joints[n][1] for n in checker.arm_joints] + [0.0, 0.0]
    hi = [checker.joints[n][2] for n in checker.arm_joints] + [0.04, 0.04]
    for k in range(tries):
        X_T, width = req.target(flip=bool(k % 2)) if getattr(req, "flippable", False) else req.target()
        tilt = pin.utils.rotate("y", math.radians(rng.uniform(-15, 15)))
        R = X_T.rotation @ tilt
        pos = X_T.translation + np.array([0.0, 0.0, rng.uniform(-0.015, 0.015)]) + R @ X_TL.translation
        rest = list(rng.uniform(lo[:7], hi[:7])) + [width / 2, width / 2]
        quat = pin.Quaternion(R).coeffs()                      # xyzw
        q = p.calculateInverseKinematics(checker.robot, tcp, pos.tolist(), quat.tolist(),
                                         lowerLimits=lo, upperLimits=hi,
                                         jointRanges=[h - l for l, h in zip(lo, hi)], restPoses=rest,
                                         maxNumIterations=200, residualThreshold=1e-5,
                                         physicsClientId=checker.cid)
        q8 = np.r_[np.clip(q[:7], lo[:7], hi[:7]), width]
        res = ik.check(requirement, q8, X_WO)
        if all(v <= (TOL_MM if key.endswith("_mm") else TOL_DEG) for key, v in res.items()):
            return True
    return False


class PyBulletChecker:
    """Robot penetration and joint limits from PyBullet's collision detection (not coal), on the
    URDF of robot model `robot` as PyBullet itself reads it."""

    def __init__(self, robot: str = "panda"):
        from ..robot import description
        urdf, _ = description(robot)
        self.prefix = f"{robot}_"
        self.cid = p.connect(p.DIRECT)
        self.robot = p.loadURDF(str(urdf), useFixedBase=True, physicsClientId=self.cid)
        self.joints = {}
        for j in range(p.getNumJoints(self.robot, physicsClientId=self.cid)):
            info = p.getJointInfo(self.robot, j, physicsClientId=self.cid)
            self.joints[info[1].decode()] = (j, info[8], info[9])
        self.arm_joints = [f"{self.prefix}joint{i}" for i in range(1, 8)]
        self.finger_joints = [f"{self.prefix}finger_joint{i}" for i in (1, 2)]
        self.bodies: list[tuple[str, int]] = []

    def tcp_link(self) -> tuple[int, pin.SE3]:
        """The URDF's link at (or nearest) the TCP, and its pose in the TCP frame: the Panda URDF
        has the TCP itself (panda_grasptarget), the FR3's has fr3_hand_tcp 1.6 mm above it."""
        from ..robot import TCP_Z_H
        hand = self.joints[f"{self.prefix}hand_joint"][0]
        for joint in (f"{self.prefix}grasptarget_hand", f"{self.prefix}hand_tcp_joint"):
            if joint in self.joints:
                j = self.joints[joint][0]
                (p_H, q_H), (p_L, _) = (p.getLinkState(self.robot, k, computeForwardKinematics=True,
                                                       physicsClientId=self.cid)[4:6] for k in (hand, j))
                R_WH = np.array(p.getMatrixFromQuaternion(q_H)).reshape(3, 3)
                p_HL = R_WH.T @ (np.asarray(p_L) - np.asarray(p_H))
                return j, pin.SE3(np.eye(3), p_HL - np.array([0.0, 0.0, TCP_Z_H]))
        raise ValueError(f"no TCP link in {self.prefix[:-1]}'s URDF")

    def _box(self, size, X: pin.SE3) -> int:
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=(0.5 * np.asarray(size)).tolist(),
                                       physicsClientId=self.cid)
        xyz, quat = geometry.xyz_quat(X)
        return p.createMultiBody(0, shape, basePosition=xyz.tolist(), baseOrientation=quat.tolist(),
                                 physicsClientId=self.cid)

    def set_scene(self, scene: Scene) -> None:
        for _, b in self.bodies:
            p.removeBody(b, physicsClientId=self.cid)
        self.bodies = []
        plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=self.cid)
        self.bodies.append(("ground", p.createMultiBody(0, plane, physicsClientId=self.cid)))
        if scene.wall is not None:
            self.bodies.append(("wall", self._box(scene.wall.size, scene.wall.X_WB)))
        for o in scene.obstacles:
            self.bodies.append((o.name, self._box(o.size, o.X_WB)))

    def check(self, q8, X_WO: pin.SE3, obj_extents, obj_center) -> dict[str, float]:
        """Joint-limit excess (rad) and the deepest robot penetration (mm) of env and object."""
        excess = 0.0
        for name, v in zip(self.arm_joints, q8[:7]):
            j, lo, hi = self.joints[name]
            excess = max(excess, lo - v, v - hi)
            p.resetJointState(self.robot, j, v, physicsClientId=self.cid)
        for name in self.finger_joints:
            j, lo, hi = self.joints[name]
            w = 0.5 * q8[7]
            excess = max(excess, lo - w, w - hi)
            p.resetJointState(self.robot, j, w, physicsClientId=self.cid)
        obj = self._box(obj_extents, X_WO * pin.SE3(np.eye(3), np.asarray(obj_center)))
        out = {"joint_limit_excess_rad": float(max(0.0, excess))}
        for label, bodies in (("env", [b for _, b in self.bodies]), ("object", [obj])):
            depth = 0.0
            for b in bodies:
                for c in p.getClosestPoints(self.robot, b, 0.0, physicsClientId=self.cid):
                    if label == "env" and b == self.bodies[0][1] and c[3] == -1:
                        continue                       # the base stands on the ground
                    depth = max(depth, -c[8])
            out[f"{label}_penetration_mm"] = depth * 1e3
        p.removeBody(obj, physicsClientId=self.cid)
        return out


def check_plan(plan: Plan, scene: Scene, checker: PyBulletChecker) -> list[str]:
    """Violations of the acceptance (empty when the plan is good)."""
    bad = []
    obj = scene.object
    corners_O = obj.corners_O
    for i, st in enumerate(plan.steps, 1):
        for k, v in st.residuals.items():
            tol = TOL_MM if k.endswith("_mm") else TOL_DEG
            if v > tol:
                bad.append(f"step {i} {st.primitive}: residual {k} = {v:.3f}")
        # independent σ^x check of the goal: resting face and (when required) the wall edge
        if i < len(plan.steps):            # the last goal is the task goal (e.g. lifted)
            X = st.goal.X
            c = geometry.transform_points(X, corners_O)
            low = np.sort(c[:, 2])[:4]
            if np.max(np.abs(low)) > TOL_MM * 1e-3:
                bad.append(f"step {i} {st.primitive}: goal not resting ({np.max(np.abs(low)) * 1e3:.2f} mm)")
            if "wall" in st.contacts.object_env:
                d = (c - scene.wall.p_WF) @ scene.wall.normal_W
                near = np.argsort(d)[:4]
                edge = near[np.argsort(c[near, 2])[:2]]
                off = np.hypot(d[edge], c[edge, 2])
                if np.max(off) > TOL_MM * 1e-3 or np.min(d) < -TOL_MM * 1e-3:
                    bad.append(f"step {i} {st.primitive}: goal not on the wall edge ({np.max(off) * 1e3:.2f} mm)")
        if st.robot_q is not None:
            r = checker.check(np.asarray(st.robot_q), st.start.X, obj.extents, obj.center_O)
            if r["joint_limit_excess_rad"] > 1e-6:
                bad.append(f"step {i} {st.primitive}: joint limit exceeded by {r['joint_limit_excess_rad']:.4f} rad")
            for k in ("env_penetration_mm", "object_penetration_mm"):
                if r[k] > TOL_MM:
                    bad.append(f"step {i} {st.primitive}: robot {k} = {r[k]:.2f}")
    return bad


@dataclass
class PairResult:
    demo: str
    scene: str
    cases: int = 0
    feasible: int = 0
    solved: int = 0
    not_shown_feasible: int = 0
    check_failures: list[str] = field(default_factory=list)
    solver_failures: list[str] = field(default_factory=list)   # default solver failed, an oracle did not
    unresolved: list[str] = field(default_factory=list)        # no oracle found a plan either
    times_ms: list[float] = field(default_factory=list)


def evaluate_pair(demo: Demo, base: Scene, n: int, seed: int, checker: PyBulletChecker) -> PairResult:
    from ..retarget.robot_ik import RobotIK
    rng = np.random.default_rng(seed)
    res = PairResult(demo.name, base.name)
    for _ in range(n):
        scene = perturb(base, rng)
        if scene is None:
            continue
        res.cases += 1
        retargeter = Retargeter(scene)
        t0 = time.perf_counter()
        try:
            plan = retargeter.plan(demo)
            ok = True
        except Infeasible as e:
            ok, why, failure = False, str(e), e
        res.times_ms.append((time.perf_counter() - t0) * 1e3)
        if ok:
            checker.set_scene(scene)
            bad = check_plan(plan, scene, checker)
            res.feasible += 1
            if bad:
                res.check_failures.extend(bad)
            else:
                res.solved += 1
            continue
        # oracle: a much larger search, other seeds
        oracle = Retargeter(scene)
        oracle._robot_ik = RobotIK(scene, max_restarts=25, max_iter=150)
        for s in range(1, 6):
            try:
                oracle.plan(demo, seed=s)
                res.feasible += 1
                res.solver_failures.append(why)
                break
            except Infeasible:
                continue
        else:
            X_fail = getattr(failure, "X_WO", None)
            if X_fail is not None:
                checker.set_scene(scene)
                if pybullet_ik_oracle(checker, oracle.robot_ik, failure.robot_requirement, X_fail, rng):
                    res.feasible += 1
                    res.solver_failures.append(why + " [found by PyBullet IK]")
                    continue
            res.not_shown_feasible += 1
            res.unresolved.append(why)
    return res


def run(n: int = 50, seed: int = 0, robot: str = "panda") -> list[PairResult]:
    from rich.console import Console
    from rich.progress import track
    from rich.table import Table

    checker = PyBulletChecker(robot)
    results = []
    for demo_name, scene_name in track(PAIRS, description="retargeting perturbed scenes"):
        demo = load_demo(folder("demos") / f"{demo_name}.yaml")
        base = load_scene(folder("scenes") / f"{scene_name}.yaml").with_robot_model(robot)
        results.append(evaluate_pair(demo, base, n, seed, checker))
    table = Table(title=f"retargeting for the {robot} over perturbed scenes (n={n} draws per pair, seed {seed})")
    for col in ("demo", "test scene", "valid scenes", "feasible", "solved", "success | feasible",
                "not shown feasible", "median ms", "p95 ms"):
        table.add_column(col)
    tot = [0, 0, 0]
    for r in results:
        tot = [tot[0] + r.cases, tot[1] + r.feasible, tot[2] + r.solved]
        table.add_row(r.demo, r.scene, str(r.cases), str(r.feasible), str(r.solved),
                      f"{100 * r.solved / max(r.feasible, 1):.1f}%", str(r.not_shown_feasible),
                      f"{np.median(r.times_ms):.1f}", f"{np.percentile(r.times_ms, 95):.1f}")
    table.add_row("all", "", str(tot[0]), str(tot[1]), str(tot[2]), f"{100 * tot[2] / max(tot[1], 1):.1f}%", "", "", "")
    Console(width=160).print(table)
    for r in results:
        for b in r.check_failures[:5]:
            Console().print(f"[red]check failed[/] {r.demo}: {b}", highlight=False)
        for b in r.solver_failures[:5]:
            Console().print(f"[yellow]feasible, default solver failed[/] {r.demo}: {b}", highlight=False)
    return results


def main(argv=None) -> list[PairResult]:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--robot", choices=ROBOT_MODELS, default="panda", help="robot model to plan for")
    a = ap.parse_args(argv)
    return run(a.n, a.seed, a.robot)


if __name__ == "__main__":
    main()
