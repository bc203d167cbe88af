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
from .push import PUSH

REGISTRY: dict[str, Primitive] = {p.name: p for p in (PUSH, PULL, PIVOT, GRASP)}

__all__ = ["Primitive", "REGISTRY"]
