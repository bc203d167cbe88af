"""grasp: Top-down grasp across the short horizontal extent."""

from __future__ import annotations

from .base import Primitive

GRASP = Primitive(
    name="grasp",
    object_env=("ground",),
    robot_object="grasp",
    description="Top-down grasp across the short horizontal extent",
)
