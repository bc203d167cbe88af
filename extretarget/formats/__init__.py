"""The file formats (shared/design/FORMATS.md): models, loading with error locations, catalogue."""

from __future__ import annotations

from pathlib import Path

from .catalogue import catalogue, catalogue_entry, objects_of_class
from .loader import FormatError, dump_yaml, load, locate, read_yaml
from .models import (ContactStat, Contacts, Demo, Diagnostics, GoalBall, LiftedGoal, ObjectSpec, Plan, PlanStep,
                     Pose, PoseGoal, RegionGoal, Scene, StepResult, TrialResult, Wall)


def load_scene(path: str | Path) -> Scene:
    return load(Scene, path)


def load_demo(path: str | Path, *, unsegmented: bool = False) -> Demo:
    """A demo and the demo scene it names (its path is relative to the demo file).

    `unsegmented`: also accept a raw track without primitives or switch times (input of `segment`)."""
    path = Path(path)
    demo = load(Demo, path, context={"unsegmented": True} if unsegmented else None)
    scene_path = (path.resolve().parent / demo.scene)
    try:
        demo._scene_model = load_scene(scene_path)
    except FormatError as e:
        if e.message == "no such file":
            data, node = read_yaml(path)
            line = next((k.start_mark.line + 1 for k, _ in node.value if k.value == "scene"), None)
            raise FormatError(path, "scene", line, f"scene file not found: {scene_path}") from None
        raise
    demo._scene_path = scene_path
    return demo


def load_plan(path: str | Path, robot_model: str | None = None, robot: str = "the scene's robot",
              fix: str = " (re-plan with `extretarget retarget`)") -> Plan:
    """A plan file; with `robot_model`, one made for another arm is refused on its robot_model line
    (its configurations are that arm's IK: the FR3's joint 6 starts at 0.54 rad, the Panda's at 0)."""
    plan = load(Plan, path)
    if robot_model is not None and plan.robot_model != robot_model:
        _, line = locate(read_yaml(path)[1], ("robot_model",))
        raise FormatError(path, "robot_model", line, f"the plan was made for the {plan.robot_model}, {robot} is "
                                                     f"the {robot_model}{fix}")
    return plan


def detect_kind(data: dict) -> str:
    """Which format a parsed YAML mapping is: scene, demo or plan."""
    if "steps" in data:
        return "plan"
    if "trajectory" in data or "primitives" in data:
        return "demo"
    return "scene"


def load_any(path: str | Path):
    data, _ = read_yaml(path)
    return {"scene": load_scene, "demo": load_demo, "plan": load_plan}[detect_kind(data)](path)


def to_yaml_dict(model) -> dict:
    return model.model_dump(mode="json", by_alias=True, exclude_none=True)


__all__ = [
    "Contacts", "Demo", "Diagnostics", "FormatError", "GoalBall", "LiftedGoal", "ObjectSpec", "Plan",
    "ContactStat", "PlanStep", "Pose", "PoseGoal", "RegionGoal", "Scene", "StepResult", "TrialResult", "Wall",
    "catalogue", "catalogue_entry", "detect_kind", "dump_yaml", "load_any", "load_demo", "load_plan",
    "load_scene", "objects_of_class", "to_yaml_dict",
]
