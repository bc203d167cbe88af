"""Training env of the learned push on the simulated Panda: the gymnasium env
`envs.push.PushPrimitiveEnv` (the suites' push steps on drawn scenes, beside their walls and
obstacles, driven through the executor as the push primitive drives the arm) behind the trainer's
`reset(task)` / `step(action)`.

The floating effectors of `env.py` are fast but not the arm: the hand yields and turns under
contact on the real impedance, and the arm has a reach. A task here is an episode's seed: the
validation and held-out sets are seed ranges (`heldout_seeds`), and `reset()` without one draws a
training seed at or above TRAIN_SEEDS, apart from both. Same observation (the hand layout) and
reward (`envs.reward.Judge`, on G_i's tolerances) as `PushEnv`.
"""

from __future__ import annotations

import numpy as np

#: Training episodes' seeds start here; the validation and held-out seed ranges lie below.
TRAIN_SEEDS = 1_000_000


def heldout_seeds(n: int, seed: int) -> list[int]:
    """The Panda's held-out (or validation) set of `n` episodes from `seed`: their seeds."""
    if seed + n > TRAIN_SEEDS:
        raise ValueError(f"held-out seeds {seed}..{seed + n - 1} reach the training seeds ({TRAIN_SEEDS}+)")
    return list(range(seed, seed + n))


class PandaPushEnv:
    """`reset(task)` / `step(action)` like `env.PushEnv`, on the Panda; `task` an episode seed.
    `options`: the gymnasium env's (`PushPrimitiveEnv`: push steps, observation layout, ...)."""

    effector = "panda"

    def __init__(self, seed: int = 0, settle: bool = False, **options):
        from ..envs.push import PushPrimitiveEnv

        self.env = PushPrimitiveEnv(settle=settle, **options)
        self.seeds = np.random.default_rng(seed)
        self.task = None                 # the episode drawn (`envs.push.PushEpisode`)

    def close(self) -> None:
        self.env.close()

    @property
    def t(self) -> int:
        return self.env.t

    def reset(self, task: int | None = None) -> np.ndarray:
        seed = int(self.seeds.integers(TRAIN_SEEDS, 2 ** 31)) if task is None else int(task)
        obs, _ = self.env.reset(seed=seed)
        self.task = self.env.episode
        return obs

    def step(self, action) -> tuple[np.ndarray, float, bool, bool, dict]:
        return self.env.step(action)
