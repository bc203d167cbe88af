"""Held-out success of a push policy: on the floating fingertip (the training env, fixed tasks), on
the simulated Panda (7 standard objects x 20 goals, half against the wall), learned vs designed,
and in the push primitive's gymnasium env (`envs.push`: the suites' push steps on drawn scenes).

Success is the authors' sim tolerance, 2 cm and 0.25 rad, on the true object pose.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..formats import GoalBall, Pose, Scene
from ..learn.env import (OPEN_X_MAX, POS_TOL, ROT_TOL, STANDARD, PushTask, heldout_tasks, sample_object, sample_task,
                        training_scene)
from ..learn.rollout import EpisodeResult, floating_success, policy_effector, run_episode, summarise
from ..primitives.push_policy import PushNetwork
from .outcome import TrialOutcome, judged
from .tables import success_table


# ----------------------------------------------------------------------------------- Panda
PANDA_SEED = 30_000


def panda_tasks(per_object: int = 20, seed: int = PANDA_SEED, objects=STANDARD,
                open_x_max: float = OPEN_X_MAX) -> list[tuple[str, PushTask]]:
    """Held-out Panda goals: per standard object (catalogue size and mass), half flush against the
    wall, from seeds the training never draws."""
    scene = training_scene()
    out = []
    for i, name in enumerate(objects):
        rng = np.random.default_rng(seed + i)
        obj = sample_object(rng, name, randomise=False)
        out += [(name, sample_task(rng, scene, obj, at_wall=k < per_object // 2, noise=False,
                                        open_x_max=open_x_max))
                for k in range(per_object)]
    return out


@dataclass
class PandaResult(TrialOutcome):
    object: str
    controller: str
    index: int
    at_wall: bool


def panda_trial(name: str, task: PushTask, controller: str, index: int = 0, seed: int = 0,
                pose_noise=(0.0, 0.0), policy=None) -> PandaResult:
    """One push on the simulated Panda with the learned or the designed controller; success on the
    true object pose (2 cm, 0.25 rad)."""
    from ..backends.sim import SimBackend
    from ..primitives.base import Task, ik_posture
    from ..retarget.robot_ik import RobotIK
    from ..execute import Executor
    from ..primitives.push import push_policy

    scene = Scene(name="push-eval", wall=training_scene().wall, object=name,
                  initial_pose=Pose.from_se3(task.X_start))
    goal = GoalBall(**Pose.from_se3(task.X_goal).model_dump(), pos_tol=POS_TOL, rot_tol_deg=math.degrees(ROT_TOL))
    pol = push_policy(controller, policy)
    t0 = time.perf_counter()
    with SimBackend(scene, seed=seed, pose_noise=pose_noise) as backend:
        push_task = Task(goal=goal, scene=scene, time_limit=30.0, posture_at=ik_posture(RobotIK(scene), seed))
        return PandaResult(name, controller, index, task.at_wall,
                           **judged(backend, goal, lambda: Executor(backend).run(pol, push_task), t0))


def _panda_job(args) -> PandaResult:
    name, task, controller, index, policy = args
    return panda_trial(name, task, controller, index, policy=policy)


def panda_table(results: list[PandaResult]) -> str:
    """Markdown: rows objects, columns controllers x (wall, no wall, all)."""
    ctrls = list(dict.fromkeys(r.controller for r in results))
    return success_table(results, lambda r: r.object,
                         lambda r: (f"{r.controller} {'wall' if r.at_wall else 'no wall'}", f"{r.controller} all"),
                         "object", column_order=[f"{c} {k}" for c in ctrls for k in ("wall", "no wall", "all")])


# ----------------------------------------------------------------------------------- gymnasium env
ENV_SEED = 40_000                    # episode seeds of the env evaluation (training draws from 1e6 up)


def env_success(policy: PushNetwork, episodes: int = 20, seed: int = ENV_SEED, settle: bool = False,
                max_steps: int | None = None, cells: list[str] | None = None) -> list[tuple[str, EpisodeResult]]:
    """The deterministic policy on the episodes of seeds `seed`.. of the push primitive's gymnasium
    env (its observation layout the policy's; `cells`: the suite cells to draw from, default all
    that push; `max_steps`: default the env's, 10 s): (push step, result) per episode."""
    from ..envs.push import suite_push_steps
    from ..learn.panda_env import PandaPushEnv, heldout_seeds

    options = {"obs_dim": policy.obs_dim} | ({} if max_steps is None else {"max_steps": max_steps})
    env = PandaPushEnv(settle=settle, steps=None if cells is None else suite_push_steps(cells=cells), **options)
    try:
        out = []
        for s in heldout_seeds(episodes, seed):
            r = run_episode(env, policy, s)
            out.append((env.task.step, r))
        return out
    finally:
        env.close()


# ----------------------------------------------------------------------------------- Table I
#: The paper's Table I tasks that push, each run on the built-in demos/TASK.yaml and
#: scenes/TASK_test.yaml through `execute.run_trial`.
TABLE1 = ("avoidance", "storage", "grasping", "retrieval")


def _table1_job(args) -> dict:
    from ..execute import run_trial

    task, obj, push, seed, policy = args
    from ..examples_data import folder

    r = run_trial(folder("demos") / f"{task}.yaml", folder("scenes") / f"{task}_test.yaml", object=obj, seed=seed, push=push, push_policy=policy)
    return {"task": task, "object": obj, "push": push, "success": r.success, "reason": r.failure_reason,
            "failed_primitive": r.failed_primitive, "sim_time": r.sim_time, "wall_time": r.wall_time}


def table1_table(rows: list[dict]) -> str:
    return success_table(rows, lambda r: r["task"], lambda r: (r["push"],), "task",
                         success=lambda r: bool(r["success"]), total=False)


def main(argv=None) -> None:
    import argparse
    import json
    import multiprocessing as mp

    from rich.console import Console

    ap = argparse.ArgumentParser(description="Learned push: held-out success on the floating effector it was "
                                             "trained on, on the Panda, and in Table I's tasks.")
    ap.add_argument("what", choices=["floating", "panda", "table1", "env"])
    ap.add_argument("--policy", type=Path, default=None, help="policy npz (default: policies/push.npz)")
    ap.add_argument("--controllers", nargs="*", default=["learned", "designed"], choices=["learned", "designed"])
    ap.add_argument("--per-object", type=int, default=20)
    ap.add_argument("--task-seed", type=int, default=None,
                    help=f"panda: seed of the goals (default {PANDA_SEED}: the acceptance set; another: a validation "
                         f"set); env: the first episode's seed (default {ENV_SEED})")
    ap.add_argument("--episodes", type=int, default=20, help="env: episodes (seeds --task-seed on)")
    ap.add_argument("--max-steps", type=int, default=None, help="env: 10 Hz steps per episode (default 100: 10 s)")
    ap.add_argument("--cells", nargs="*", default=None, help="env: the generalization suite's cells to draw from "
                                                            "(default: every nominal cell that pushes)")
    ap.add_argument("--objects", nargs="*", default=list(STANDARD))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--obstacles", action="store_true", help="floating: the held-out tasks with obstacles")
    ap.add_argument("--open-x-max", type=float, default=OPEN_X_MAX,
                    help="floating, panda: goals not at the wall lie at x 0.35 m to this (m)")
    ap.add_argument("--reach", action="store_true", help="floating: the fingertip kept within the arm's reach")
    ap.add_argument("--settle", action="store_true", help="floating, env: success needs the object at rest in the goal")
    a = ap.parse_args(argv)
    console = Console()
    if a.episodes < 1 or (a.max_steps is not None and a.max_steps < 1):
        console.print("--episodes and --max-steps must be at least 1", style="red")
        raise SystemExit(2)
    from ..primitives.push_learned import DEFAULT_POLICY
    policy = PushNetwork.load(a.policy or DEFAULT_POLICY) if "learned" in a.controllers or a.what in ("floating", "env") \
        else None
    if a.what == "floating":
        tasks = heldout_tasks(obstacles=a.obstacles, open_x_max=a.open_x_max)
        results = floating_success(policy, tasks, obstacles=a.obstacles, reach=a.reach, settle=a.settle)
        res = summarise(results) | {"effector": policy_effector(policy), "obstacles": a.obstacles,
                                    "open_x_max": a.open_x_max, "reach": a.reach, "settle": a.settle}
        if a.obstacles:
            res["with_obstacle"] = summarise([r for r, t in zip(results, tasks) if t.obstacles])
        console.print(res)
        if a.json:
            a.json.write_text(json.dumps(res, indent=1))
        return
    if a.what == "env":
        pairs = env_success(policy, a.episodes, ENV_SEED if a.task_seed is None else a.task_seed, a.settle,
                            a.max_steps, a.cells)
        res = summarise([r for _, r in pairs]) | {"policy": str(a.policy or DEFAULT_POLICY), "settle": a.settle,
                                                  "by_step": {k: summarise([r for n, r in pairs if n == k])["success"]
                                                              for k in sorted({n for n, _ in pairs})}}
        console.print(res)
        if a.json:
            a.json.write_text(json.dumps(res, indent=1))
        return
    if a.what == "table1":
        jobs = [(t, o, c, 0, a.policy) for t in TABLE1 for o in a.objects for c in a.controllers]
        rows = []
        with mp.get_context("spawn").Pool(a.workers) as pool:
            for r in pool.imap(_table1_job, jobs):
                rows.append(r)
                mark = "[green]ok[/]" if r["success"] else f"[red]FAIL[/] {r['failed_primitive']}: {r['reason']}"
                console.print(f"{r['push']:8s} {r['task']:10s} {r['object']:10s} {mark} "
                              f"(wall {r['wall_time']:.1f} s)", highlight=False)
                if a.json:
                    a.json.write_text(json.dumps(rows, indent=1))
        console.print(table1_table(rows), highlight=False)
        return
    jobs = [(n, t, c, i, policy) for c in a.controllers
            for i, (n, t) in enumerate(panda_tasks(a.per_object, seed=PANDA_SEED if a.task_seed is None else a.task_seed,
                                                   objects=a.objects, open_x_max=a.open_x_max))]
    results = []
    with mp.get_context("spawn").Pool(a.workers) as pool:
        for r in pool.imap(_panda_job, jobs):
            results.append(r)
            mark = "[green]ok[/]" if r.success else f"[red]FAIL[/] {r.reason}"
            console.print(f"{r.controller:8s} {r.object:10s} #{r.index:3d} {'wall' if r.at_wall else '    '} "
                          f"{mark} (err {r.pos_err * 100:.1f} cm {r.rot_err_deg:.0f} deg, sim {r.sim_time:.1f} s, "
                          f"wall {r.wall_time:.1f} s)", highlight=False)
            if a.json:
                a.json.write_text(json.dumps([x.__dict__ for x in results], indent=1))
    console.print(panda_table(results), highlight=False)


if __name__ == "__main__":
    main()
