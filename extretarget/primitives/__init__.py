"""The primitive library (paper Sec. IV-A, Table "Extrinsic manipulation primitives").

Each primitive lives in its own file and declares its contact configuration σ (object-environment
requirements σ^x, robot-object requirement σ^q) and its controller. Adding a primitive means one new
file plus one line here.
"""

from __future__ import annotations

from .base import Primitive
from .grasp import GRASP
from .pivot import PIVOT
from .pull import PULL
from .push import PUSH, PUSH_KINDS, PushController

REGISTRY: dict[str, Primitive] = {p.name: p for p in (PUSH, PULL, PIVOT, GRASP)}



def push_controller(kind: str = "designed", policy=None):
    """The push primitive's controller by name: "designed" (`push.py`; the fallback and the baseline)
    or "learned" (a PPO policy, by default the shipped policies/push.npz, `push_learned.py`)."""
    if kind == "learned":
        from .push_learned import LearnedPushController
        return LearnedPushController(policy)
    if kind == "designed":
        return PushController()
    raise ValueError(f"push controller {kind!r} is not available (available: {', '.join(PUSH_KINDS)})")


__all__ = ["Primitive", "REGISTRY", "push_controller"]
