"""Scene families: a test scene drawn per trial from ranges about a scene file (suite cell `family:`).

A draw (a "variant") is a small dict of offsets from the scene file: the wall moved along world x
and turned about its bottom edge's centre, each obstacle moved in x and y, the object's start moved
and turned. It is drawn from the trial's seed, and a start that overlaps an obstacle or the wall is
redrawn from the same stream, so a trial's variant is a function of its seed alone. `apply_variant`
builds the scene; the trial record keeps both, so a trial reruns alone (`report rerun`).

A start against the wall (within 1 cm) stays against the moved wall. A task goal region or pose
(`goal_with: wall`) moves with the wall's bottom-edge centre.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from . import geometry
from .formats import PoseGoal, RegionGoal, Scene
from .formats.models import Strict

#: m: a drawn start must be this clear of every obstacle.
START_CLEARANCE = 0.01
MAX_DRAWS = 100


class Range(Strict):
    """Uniform on [lo, hi]; written `[lo, hi]` or a single number `a` for [-a, a]."""

    lo: float = 0.0
    hi: float = 0.0

    @model_validator(mode="before")
    @classmethod
    def _short(cls, v):
        if isinstance(v, (int, float)):
            return {"lo": -abs(v), "hi": abs(v)}
        if isinstance(v, (list, tuple)):
            if len(v) != 2:
                raise ValueError("a range is [lo, hi] or one number a for [-a, a]")
            return {"lo": v[0], "hi": v[1]}
        return v

    @model_validator(mode="after")
    def _ordered(self):
        if self.lo > self.hi:
            raise ValueError(f"range lo {self.lo} is above hi {self.hi}")
        return self

    def draw(self, rng: np.random.Generator, size=None):
        return rng.uniform(self.lo, self.hi, size) if self.hi > self.lo else (
            self.lo if size is None else np.full(size, self.lo))


class SceneFamily(Strict):
    wall_dx: Range = Field(default_factory=Range)          # m, along world x
    wall_dyaw_deg: Range = Field(default_factory=Range)
    obstacle_dx: Range = Field(default_factory=Range)      # m, each obstacle independently
    obstacle_dy: Range = Field(default_factory=Range)
    start_dx: Range = Field(default_factory=Range)         # m: the object's start region
    start_dy: Range = Field(default_factory=Range)
    start_dyaw_deg: Range = Field(default_factory=Range)
    goal_with: Literal["wall", "none"] = "none"

    def draw(self, scene: Scene, rng: np.random.Generator) -> dict:
        """A variant of `scene` (with its object set) whose start is clear of the environment."""
        for _ in range(MAX_DRAWS):
            v = {"wall": [float(self.wall_dx.draw(rng)), float(self.wall_dyaw_deg.draw(rng))],
                 "obstacles": [[float(self.obstacle_dx.draw(rng)), float(self.obstacle_dy.draw(rng))]
                               for _ in scene.obstacles],
                 "start": [float(self.start_dx.draw(rng)), float(self.start_dy.draw(rng)),
                           float(self.start_dyaw_deg.draw(rng))],
                 "goal_with": self.goal_with}
            if start_clear(apply_variant(scene, v)):
                return v
        raise ValueError(f"scene family of {scene.name}: no start clear of the environment in "
                         f"{MAX_DRAWS} draws (narrow the ranges)")


def start_clear(scene: Scene) -> bool:
    """The object's start neither penetrates the wall nor comes within START_CLEARANCE of an obstacle,
    and no obstacle stands in the wall."""
    from .contacts.clearance import Clearance

    X = scene.initial_pose.X
    if scene.wall is not None:
        if scene.wall_clearance(X) < -1e-4:
            return False
        for ob in scene.obstacles:
            corners = geometry.transform_points(ob.X_WB, geometry.box_corners(ob.size))
            if np.min((corners - scene.wall.p_WF) @ scene.wall.normal_W) < 0:
                return False
    d = Clearance(scene, scene.object, include_wall=False).distances(X)[0]
    return bool(np.all(d >= START_CLEARANCE))


def apply_variant(scene: Scene, v: dict) -> Scene:
    """`scene` (its object already set) with the drawn offsets of variant `v` applied."""
    out = scene
    dx, dyaw = v.get("wall", (0.0, 0.0))
    if scene.wall is not None and (dx or dyaw):
        out = out.with_wall(scene.wall.model_copy(update={"x": scene.wall.x + dx,
                                                          "yaw_deg": scene.wall.yaw_deg + dyaw}))
        if v.get("goal_with") == "wall" and scene.goal is not None:
            out = out.model_copy(update={"goal": _moved_goal(scene.goal, out.wall.p_WF - scene.wall.p_WF)})
    offsets = v.get("obstacles") or []
    if offsets:
        out = out.model_copy(update={"obstacles": [
            ob.model_copy(update={"xy": [ob.xy[0] + o[0], ob.xy[1] + o[1]]})
            for ob, o in zip(scene.obstacles, offsets)]})
    sx, sy, syaw = v.get("start", (0.0, 0.0, 0.0))
    if sx or sy or syaw:
        out = out.with_moved_start([sx, sy], np.radians(syaw))
    return out


def _moved_goal(goal, d: np.ndarray):
    if isinstance(goal, RegionGoal):
        return goal.model_copy(update={"min": (np.asarray(goal.min) + d).tolist(),
                                       "max": (np.asarray(goal.max) + d).tolist()})
    if isinstance(goal, PoseGoal):
        return goal.model_copy(update={"xyz": (np.asarray(goal.xyz) + d).tolist()})
    return goal


__all__ = ["Range", "SceneFamily", "apply_variant", "start_clear"]
