"""Training env of the learned push on the simulated Panda itself: the sim backend (torque-level
arm under Cartesian impedance, 240 Hz physics), driven exactly as the push primitive drives it
(`primitives.push_learned.ArmPusher`: the approach, then leashed 10 Hz TCP velocity commands).

The floating effectors of `env.py` are fast but not the arm: the hand yields and turns under
contact on the real impedance, and the arm has a reach. Fine-tuning a floating-effector policy
here trains on what the policy will drive, at about a third of the floating env's speed. Same
tasks, observation and reward (`env.Judge`) as `PushEnv`; the object's pose is observed without
tracker noise (the backend's noise is fixed per backend), the episode starts after the approach.
"""

from __future__ import annotations

import numpy as np

from ..formats import GoalBall, Pose
from ..primitives.base import Task, ik_posture
from .env import (EPISODE_STEPS, OPEN_X_MAX, POS_TOL, ROT_TOL, Judge, PushTask, obs_dim, sample_object, sample_task,
                  training_scene)


class PandaPushEnv:
    """`reset(task)` / `step(action)` like `env.PushEnv`, on the Panda."""

    effector = "panda"

    def __init__(self, seed: int = 0, scene=None, max_dist: float = 0.30, open_x_max: float = OPEN_X_MAX,
                 settle: bool = False):
        from ..backends.sim import SimBackend
        from ..execute import Executor
        from ..retarget.robot_ik import RobotIK

        self.scene = training_scene() if scene is None else scene
        self.max_dist, self.open_x_max, self.settle = max_dist, open_x_max, settle
        self.rng = np.random.default_rng(seed)
        self.backend = SimBackend(self.scene, seed=seed)
        self.executor = Executor(self.backend)
        self.posture_at = ik_posture(RobotIK(self.scene), seed)      # one IK (and collision world) per env
        self.task: PushTask | None = None

    def close(self) -> None:
        self.backend.close()

    def sample(self) -> PushTask:
        return sample_task(self.rng, self.scene, sample_object(self.rng), max_dist=self.max_dist,
                           open_x_max=self.open_x_max, noise=False)

    def tip_xy(self) -> np.ndarray:
        return self.arm.tcp_xy()

    def reset(self, task: PushTask | None = None) -> np.ndarray:
        from ..primitives.push_learned import ArmPusher

        task = self.sample() if task is None else task
        self.task = task
        b = self.backend
        b.world.replace_object(task.obj)
        b.reset(X_WO=task.X_start, width=0.0)
        ex = self.executor
        ex.resync()
        scene = self.scene.model_copy(update={"object": task.obj})
        goal = GoalBall(**Pose.from_se3(task.X_goal).model_dump(), pos_tol=POS_TOL,
                        rot_tol_deg=float(np.degrees(ROT_TOL)))
        self.arm = ArmPusher(ex.io, Task(goal=goal, scene=scene, time_limit=EPISODE_STEPS / 10.0,
                                         posture_at=self.posture_at), obs_dim(self.effector))
        ex.drive(self.arm.start())
        self.t = 0
        self.action = np.zeros(2)
        X = b.object_pose()
        self.judge = Judge(self.arm.observer, X, self.arm.tcp_xy(), self.settle)
        return self.arm.observe(X, self.action)

    def step(self, action) -> tuple[np.ndarray, float, bool, bool, dict]:
        from ..backends.sim import ObjectKnockedOff

        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        try:
            self.executor.drive(self.arm.command(a))
        except ObjectKnockedOff:
            e, dyaw = self.arm.observer.errors(self.task.X_start)
            return self.arm.observe(self.task.X_start, a), -5.0, True, False, {
                "success": False, "pos_err": float(np.linalg.norm(e)), "rot_err": abs(dyaw)}
        self.t += 1
        self.action = a
        X = self.backend.object_pose()
        reward, success, failed, info = self.judge(X, self.arm.tcp_xy(), self.t)
        truncated = not (success or failed) and self.t >= EPISODE_STEPS
        return self.arm.observe(X, a), float(reward), success or failed, truncated, info
