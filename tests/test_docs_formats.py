"""docs/formats.md is the users' specification: every example in it loads with the models that
read that file, and every field those models accept is documented in the file's section."""

from __future__ import annotations

import inspect
import re
import typing
from pathlib import Path

import pydantic
import pytest

from extretarget.backends.pose_stream import decode
from extretarget.demos.tracker_log import read_log
from extretarget.examples_data import copy_examples
from extretarget.formats import Demo, Plan, Scene, TrialResult, load, load_demo, load_scene
from extretarget.formats.robot_config import RobotConfig, load_robot_config
from extretarget.perception.config import Camera, TagSet, load_camera, load_tags
from extretarget.report.suite import Suite, load_suite

DOC = Path(__file__).resolve().parents[1] / "docs" / "formats.md"
TEXT = DOC.read_text()
EXAMPLE = re.compile(r"<!-- example: (?P<kind>[\w-]+) -->\n```\w+\n(?P<body>.*?)```", re.S)

# kind of example -> (where it is written inside a copy of the examples, how it is loaded)
LOADERS = {
    "scene": ("scenes/example.yaml", load_scene),
    "demo": ("demos/example.yaml", load_demo),
    "tracker-log": ("demos/example.csv", read_log),
    "plan": ("out/example.yaml", lambda p: load(Plan, p)),
    "trial": ("out/example.json", lambda p: TrialResult.model_validate_json(p.read_text())),
    "suite": ("scenes/suites/example.yaml", load_suite),
    "robot": ("robot.yaml", load_robot_config),
    "camera": ("camera.yaml", load_camera),
    "tags": ("tags.yaml", load_tags),
    "pose-message": ("pose.json", lambda p: decode(p.read_bytes())),
}
def _examples() -> list[tuple[str, str]]:
    return [(m["kind"], m["body"]) for m in EXAMPLE.finditer(TEXT)]


def test_every_format_has_an_example():
    assert set(LOADERS) == {kind for kind, _ in _examples()}


@pytest.mark.parametrize("kind,body", _examples(), ids=[k for k, _ in _examples()])
def test_example_loads(kind, body, tmp_path):
    copy_examples(tmp_path)      # the examples' relative paths point at the built-in files
    where, loader = LOADERS[kind]
    path = tmp_path / where
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(body)
    assert loader(path) is not None


def _models(model: type[pydantic.BaseModel]) -> list[type[pydantic.BaseModel]]:
    """The model and every model nested in its fields."""
    found: list = []

    def visit(tp) -> None:
        if inspect.isclass(tp) and issubclass(tp, pydantic.BaseModel):
            if tp not in found:
                found.append(tp)
                for f in tp.model_fields.values():
                    visit(f.annotation)
        for arg in typing.get_args(tp):
            visit(arg)
    visit(model)
    return found


# each file's section heading -> the model that reads the file
ROOT_MODELS = {"## Scene (": Scene, "## Demo (": Demo, "## Plan (": Plan, "## Trial record (": TrialResult,
               "## Suite (": Suite, "## Robot configuration (": RobotConfig, "## Camera (": Camera,
               "## Tags (": TagSet}


def _section(heading: str) -> str:
    return TEXT.split("\n" + heading, 1)[1].split("\n## ", 1)[0]


@pytest.mark.parametrize("heading", list(ROOT_MODELS))
def test_every_field_is_documented(heading):
    root = ROOT_MODELS[heading]
    section = _section(heading) + _section("## General rules")     # poses are described once
    # a field counts as documented where the text names it in backticks (`wall.x`, `steps[].goal`)
    # or an example's line that sets it carries a comment
    prose = re.sub(r"```.*?```", "", section, flags=re.S)
    words = {w for d in re.findall(r"`([^`]+)`", prose) for w in re.findall(r"\w+", d)}
    words |= set(re.findall(r"^\s*(?:- )?(\w+):[^#\n]*#", section, re.M))
    missing = [f"{m.__name__}.{f.alias or name}" for m in _models(root)
               for name, f in m.model_fields.items() if (f.alias or name) not in words]
    assert not missing, f"{heading}: undocumented fields {missing}"
