"""pull: Pull from the top: press down on the top face and drag."""

from __future__ import annotations

from .base import Primitive

PULL = Primitive(
    name="pull",
    object_env=("ground",),
    robot_object="top",
    description="Pull from the top: press down on the top face and drag",
)
