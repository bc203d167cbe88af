"""Gymnasium environments over the executor (the `gym` extra): a primitive's task on a drawn scene.

    push.py    `PushPrimitiveEnv`, id "extretarget/Push-v0": the learned push on the arm beside
               the suites' fixtures (registered with gymnasium when imported)
    reward.py  the push's reward and episode end (`Judge`), shared with the floating training envs

`extretarget.envs.PushPrimitiveEnv` imports push.py (and gymnasium) on first use, so the reward is
importable without the extra.
"""

from __future__ import annotations


def __getattr__(name: str):
    if name == "PushPrimitiveEnv":
        from .push import PushPrimitiveEnv
        return PushPrimitiveEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
