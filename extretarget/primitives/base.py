"""What a primitive declares: its contact configuration σ and its controller."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable


@dataclass(frozen=True)
class Primitive:
    name: str
    object_env: tuple[str, ...]          # σ^x: object-environment contact requirements
    robot_object: str | None             # σ^q: robot-object contact requirement (None: decided by π)
    description: str = ""
    # Factory of the closed-loop controller run by `execute`; set by the primitive's file.
    controller: Callable[..., Any] | None = field(default=None, compare=False)
