"""push: Push from the side; the policy chooses its own contact."""

from __future__ import annotations

from .base import Primitive

PUSH = Primitive(
    name="push",
    object_env=("ground",),
    robot_object=None,
    description="Push from the side; the policy chooses its own contact",
)
