"""The plan: Algorithm 1's goals G_i and the robot contacts at every switch (paper Sec. IV-C/IV-E).

    x̃_i       = motion_i(G_{i-1}), G_0 = x_0     (remap_x; see remap.py for why G_{i-1}, not x̃_{i-1})
    G_i       = retarget_x(σ_i^x ∪ σ_{i+1}^x, x̃_i)        i = 1..N-1   (x̃_i itself with --no-retarget-x)
    G_N       = the task goal 𝒢
    G_i       = x̃_i   where primitive i+1 starts from primitive i's hand contact (it holds the object:
                        the switch is not at a freestanding state, no σ^x applies to retarget onto)
    q_i       = retarget_q(σ_i^q, start of step i)
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pinocchio as pin

from .. import geometry
from ..formats import (Contacts, Demo, Diagnostics, GoalBall, LiftedGoal, Plan, PlanStep, Pose, PoseGoal,
                       RegionGoal, Scene)
from ..primitives import REGISTRY
from .object_ik import ObjectIK
from .remap import apply_motion, demo_motions


class Infeasible(RuntimeError):
    """A step whose contact requirement cannot be met: names the primitive and the requirement."""

    def __init__(self, step: int, primitive: str, requirement: str, residual: float, unit: str = "mm",
                 what: str = ""):
        self.step, self.primitive, self.requirement, self.residual = step, primitive, requirement, residual
        super().__init__(f"step {step} ({primitive}): contact requirement '{requirement}' cannot be met"
                         f"{': ' + what if what else ''} (smallest residual reached {residual:.2f} {unit})")


def _goal_ball(X: pin.SE3, primitive: str) -> GoalBall:
    p = REGISTRY[primitive]
    xyz, quat = geometry.xyz_quat(X)
    # built from a pose and the registry's tolerances, valid by construction: no validation per plan
    return GoalBall.model_construct(xyz=xyz.tolist(), quat_xyzw=quat.tolist(), pos_tol=p.pos_tol,
                                    rot_tol_deg=p.rot_tol_deg)


def _pose(X: pin.SE3) -> Pose:
    xyz, quat = geometry.xyz_quat(X)
    return Pose.model_construct(xyz=xyz.tolist(), quat_xyzw=quat.tolist())


def task_goal(scene: Scene, last_primitive: str, X_last: pin.SE3, X_guess: pin.SE3) -> GoalBall:
    """G_N: the scene's task goal as an ε-ball the last primitive drives toward.

    `X_last` is where the last primitive starts, `X_guess` the remapped (and, for ground primitives,
    retargeted) last demo pose. Without a goal in the scene: lifted for a grasp, else that pose.
    """
    goal = scene.goal
    p = REGISTRY[last_primitive]
    if goal is None and last_primitive == "grasp":
        goal = LiftedGoal(kind="lifted")
    if isinstance(goal, LiftedGoal):
        X = pin.SE3(X_last.rotation, X_last.translation + np.array([0.0, 0.0, goal.height]))
        return _goal_ball(X, last_primitive)
    if isinstance(goal, PoseGoal):
        R = X_guess.rotation
        if goal.yaw_deg is not None:
            # keep the resting face, set the yaw: rotate about z by the difference of headings
            yaw_now = math.atan2(R[1, 0], R[0, 0])
            R = pin.utils.rotate("z", math.radians(goal.yaw_deg) - yaw_now) @ R
        # resting at the goal: the height follows the object (the file's z is for the scene's object)
        xyz = np.array(goal.xyz, dtype=float)
        xyz[2] = geometry.rest_height(R, scene.object.corners_O)
        return GoalBall(xyz=xyz.tolist(), quat_xyzw=geometry.xyz_quat(pin.SE3(R, np.zeros(3)))[1].tolist(),
                        pos_tol=goal.pos_tol, rot_tol_deg=goal.rot_tol_deg)
    if isinstance(goal, RegionGoal):
        lo, hi = np.asarray(goal.min), np.asarray(goal.max)
        p_goal = np.clip(X_guess.translation, lo, hi)
        X = pin.SE3(X_guess.rotation, p_goal)
        half = float(np.min(hi - lo)) / 2
        return GoalBall(**_goal_ball(X, last_primitive).model_dump(exclude={"pos_tol", "rot_tol_deg"}),
                        pos_tol=min(p.pos_tol, half), rot_tol_deg=p.rot_tol_deg)
    return _goal_ball(X_guess, last_primitive)


def _rel(path: Path | str | None, start: Path | None) -> str:
    if path is None:
        return ""
    if start is None:
        return str(path)
    return os.path.relpath(Path(path).resolve(), start.resolve().parent)


class Retargeter:
    """retarget_x and retarget_q for one test scene; the geometry and robot model are built once."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self.object_ik = ObjectIK(scene)
        self._robot_ik = None
        self._motions: dict[int, tuple[Demo, list]] = {}

    def _demo_motions(self, demo: Demo) -> list:
        """The demo's motions in this scene's wall frame, computed once per demo (they do not
        depend on the initial pose); the demo is kept with them so its id stays its own."""
        hit = self._motions.get(id(demo))
        if hit is None or hit[0] is not demo:
            hit = self._motions[id(demo)] = (demo, demo_motions(demo, self.scene))
        return hit[1]

    @property
    def robot_ik(self):
        if self._robot_ik is None:
            from .robot_ik import RobotIK
            self._robot_ik = RobotIK(self.scene)
        return self._robot_ik

    def plan(self, demo: Demo, *, retarget_x: bool = True, seed: int = 0, x0: pin.SE3 | None = None,
             demo_path=None, scene_path=None, plan_path=None) -> Plan:
        prims = demo.primitives
        N = len(prims)
        scene = self.scene if x0 is None else self.scene.model_copy(update={"initial_pose": _pose(x0)})
        motions = self._demo_motions(demo)
        starts = [scene.initial_pose.X]
        goals: list[GoalBall] = []
        residuals: list[dict] = []
        times: list[float] = []
        contacts: list[list[str]] = []
        restarts = 0
        for i in range(1, N + 1):
            # a switch into a primitive that keeps the hand contact (e.g. place after grasp) has the
            # object in the hand, touching nothing of the environment
            held = i < N and REGISTRY[prims[i]].from_previous_contact
            names = [] if held else list(REGISTRY[prims[i - 1]].object_env)
            if i < N and not held:
                names += [n for n in REGISTRY[prims[i]].object_env if n not in names]
            contacts.append(names)
            X_guess = apply_motion(starts[-1], motions[i - 1])
            if i == N:
                # the last goal is the task goal 𝒢. Pose and lifted goals are the user's; otherwise the
                # remapped last pose is kept resting and clear (it may lie inside the test wall).
                res, ms = {}, 0.0
                if retarget_x and prims[-1] != "grasp" and not isinstance(scene.goal, (PoseGoal, LiftedGoal)):
                    r = self.object_ik.solve(names, X_guess, seed=seed)
                    restarts += r.restarts
                    if not r.success:
                        raise Infeasible(N, prims[-1], r.failed or "ground", r.worst)
                    X_guess, res, ms = r.X_WO, r.residuals, r.solve_ms
                goal = task_goal(scene, prims[-1], starts[-1], X_guess)
                if isinstance(scene.goal, PoseGoal):
                    overlap = -float(np.min(self.object_ik.clearance.distances(goal.X)[0], initial=np.inf))
                    res = {"penetration_mm": max(0.0, overlap) * 1e3}
                    if retarget_x and overlap > 1e-3:
                        raise Infeasible(N, prims[-1], "clearance", overlap * 1e3,
                                         what="the task goal overlaps the environment")
            elif retarget_x and not held:
                r = self.object_ik.solve(names, X_guess, seed=seed)
                restarts += r.restarts
                if not r.success:
                    owner = prims[i] if r.failed in REGISTRY[prims[i]].object_env else prims[i - 1]
                    raise Infeasible(i + 1 if owner == prims[i] else i, owner, r.failed or "ground", r.worst,
                                     "deg" if (r.failed or "").endswith("deg") else "mm")
                goal, res, ms = _goal_ball(r.X_WO, prims[i - 1]), r.residuals, r.solve_ms
            else:
                goal, res, ms = _goal_ball(X_guess, prims[i - 1]), {}, 0.0
            goals.append(goal)
            residuals.append(res)
            times.append(ms)
            if i < N:
                starts.append(goal.X)

        steps = []
        for i, prim in enumerate(prims):
            req = REGISTRY[prim].robot_object
            q = None
            res = dict(residuals[i])
            ms = times[i]
            # a primitive that starts holding the object keeps the previous step's hand contact
            if req is not None and not REGISTRY[prim].from_previous_contact:
                qr = self.robot_ik.solve(req, starts[i], seed=seed)
                ms += qr.solve_ms
                restarts += qr.restarts
                if qr.success:
                    q = [float(v) for v in qr.q]
                    res.update(qr.residuals)
                elif retarget_x:
                    err = Infeasible(i + 1, prim, qr.failed or req, qr.best_residual)
                    err.X_WO, err.robot_requirement = starts[i], req
                    raise err
                # the ablation keeps going: execute re-solves from the observed pose and fails there
            # valid by construction (known primitive, unit quaternions): no validation per step
            steps.append(PlanStep.model_construct(
                primitive=prim, start=_pose(starts[i]), goal=goals[i],
                contacts=Contacts.model_construct(object_env=contacts[i], robot_object=req or "none"),
                robot_q=q, residuals={k: round(float(v), 4) for k, v in res.items()},
                solve_ms=round(ms, 3)))
        plan_path = Path(plan_path) if plan_path is not None else None
        return Plan(demo=_rel(demo_path, plan_path) or demo.name, scene=_rel(scene_path, plan_path) or scene.name,
                    retarget_x=retarget_x, robot_model=scene.robot.model, steps=steps,
                    diagnostics=Diagnostics(total_solve_ms=round(sum(s.solve_ms for s in steps), 3),
                                            restarts=restarts))


def build_plan(demo: Demo, scene: Scene, *, retarget_x: bool = True, seed: int = 0,
               demo_path=None, scene_path=None, plan_path=None) -> Plan:
    """Retarget `demo` onto `scene` (see the module docstring)."""
    return Retargeter(scene).plan(demo, retarget_x=retarget_x, seed=seed, demo_path=demo_path,
                                  scene_path=scene_path, plan_path=plan_path)


__all__ = ["Infeasible", "Retargeter", "build_plan", "task_goal"]
