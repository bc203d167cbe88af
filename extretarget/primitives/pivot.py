"""pivot: Pivot against the wall: stand the object up about its wall-side bottom edge."""

from __future__ import annotations

from .base import Primitive

PIVOT = Primitive(
    name="pivot",
    object_env=("ground", "wall"),
    robot_object="antipodal",
    description="Pivot against the wall: stand the object up about its wall-side bottom edge",
)
