"""Episodes of a push policy in the training envs: the env of an effector (`make_env`), one
episode (`run_episode`), success on the held-out tasks (`floating_success`) and its summary; used
by the training loop's validation and by `extretarget.evaluate.learned_push`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..primitives.push_policy import PushNetwork
from .env import EFFECTORS, OPEN_X_MAX, PushEnv, PushTask, heldout_tasks, obs_layout


def make_env(effector: str, seed: int = 0, max_dist: float = 0.30, obstacles: bool = False,
             open_x_max: float = OPEN_X_MAX, reach: bool = False, settle: bool = False,
             sees_reach: bool = False, wall_x: tuple[float, float] | None = None):
    """The push env of an effector (one of `EFFECTORS`), with obstacles or without; `reach` keeps a
    fingertip within the arm's reach (the hand and the arm always are); `settle`: success needs
    the object at rest in the goal (`Judge`); `sees_reach`, `wall_x`: see `PushEnv`. The Panda's
    env draws the suites' push steps (`panda_env`): the sampled tasks' `max_dist`, `open_x_max`
    and `reach` do not apply there."""
    if effector == "panda":
        if obstacles or sees_reach or wall_x is not None:
            raise ValueError("the Panda push env draws its fixtures from the suites' scenes: no sampled "
                             "obstacles, reach inputs or moved walls (train with them on a floating effector)")
        from .panda_env import PandaPushEnv
        return PandaPushEnv(seed=seed, settle=settle)
    if effector not in EFFECTORS:
        raise ValueError(f"unknown effector {effector!r}; expected one of {', '.join(EFFECTORS)}")
    return PushEnv(seed=seed, effector=effector, max_dist=max_dist, obstacles=obstacles, open_x_max=open_x_max,
                   reach=reach, settle=settle, sees_reach=sees_reach, wall_x=wall_x)


@dataclass
class EpisodeResult:
    success: bool
    at_wall: bool
    pos_err: float
    rot_err: float
    steps: int
    distance: float                  # start-goal distance, m


def run_episode(env: PushEnv, policy, task: PushTask | int) -> EpisodeResult:
    """One deterministic episode of `policy` on `task` (a `PushTask`; on the Panda an episode seed,
    the env then holds the episode it drew)."""
    obs = env.reset(task)
    task = env.task
    info = {}
    while True:
        obs, _, term, trunc, info = env.step(policy(obs))
        if term or trunc:
            break
    dist = float(np.linalg.norm(task.X_goal.translation[:2] - task.X_start.translation[:2]))
    return EpisodeResult(bool(info["success"]), task.at_wall, info["pos_err"], info["rot_err"], env.t, dist)


def policy_effector(policy: PushNetwork) -> str:
    """The effector a policy was trained on (policies from before the hand: the fingertip)."""
    return policy.meta.get("observation", {}).get("effector", "fingertip")


def heldout_set(effector: str, n: int = 200, seed: int = 10_000, obstacles: bool = False,
                open_x_max: float = OPEN_X_MAX, wall_x: tuple[float, float] | None = None) -> list:
    """The fixed held-out (or, from another seed, validation) tasks of an effector: `heldout_tasks`,
    on the Panda the seeds of its env's episodes."""
    if effector == "panda":
        from .panda_env import heldout_seeds
        return heldout_seeds(n, seed)
    return heldout_tasks(n, seed, obstacles=obstacles, open_x_max=open_x_max, wall_x=wall_x)


def floating_success(policy: PushNetwork, tasks: list[PushTask] | None = None, env: PushEnv | None = None,
                     obstacles: bool = False, reach: bool = False, settle: bool = False) -> list[EpisodeResult]:
    """The policy on the effector it was trained on (default: the 200 fixed held-out tasks, with
    `obstacles` the same with an obstacle beside the path in 60% of them; on the Panda 200 episode
    seeds; `reach`: a fingertip kept within the arm's reach; `settle`: success needs the object at
    rest), in this process."""
    effector = policy_effector(policy)
    tasks = heldout_set(effector, obstacles=obstacles) if tasks is None else tasks
    own = env is None
    obstacles = obstacles or any(getattr(t, "obstacles", ()) for t in tasks)
    if own:
        _, sees_obstacles, sees_reach = obs_layout(policy.obs_dim)
        env = make_env(effector, settle=settle) if effector == "panda" else \
            PushEnv(effector=effector, obstacles=obstacles, observe_obstacles=sees_obstacles,
                    reach=reach, settle=settle, sees_reach=sees_reach)
    try:
        return [run_episode(env, policy, t) for t in tasks]
    finally:
        if own:
            env.close()


def summarise(results: list[EpisodeResult]) -> dict:
    def rate(rs):
        return round(100.0 * sum(r.success for r in rs) / len(rs), 1) if rs else None

    return {"n": len(results), "success": rate(results),
            "wall": rate([r for r in results if r.at_wall]),
            "no_wall": rate([r for r in results if not r.at_wall]),
            "short_5_15cm": rate([r for r in results if r.distance < 0.15]),
            "long_15_30cm": rate([r for r in results if r.distance >= 0.15])}
