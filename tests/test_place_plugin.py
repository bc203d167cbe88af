"""A primitive from outside the package (issue 27 item 4): examples/place_primitive's `place`, found
through the entry-point group `extretarget.primitives`, in a push-pivot-grasp-place demo that
validates, retargets and executes like any other; without the plugin the demo fails on one line.

The tests that need the plugin are skipped where it is not installed (CI installs it:
`pip install -e examples/place_primitive`); the test of the missing plugin hides its entry point
in a subprocess and runs everywhere."""

import json
import subprocess
import sys
from importlib.metadata import entry_points
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "place_primitive"
DEMO = EXAMPLE / "demos" / "push_pivot_grasp_place.yaml"
SCENE = EXAMPLE / "scenes" / "place_test.yaml"

installed = any(ep.name == "place" for ep in entry_points(group="extretarget.primitives"))
needs_plugin = pytest.mark.skipif(not installed, reason="the place plugin is not installed "
                                  "(pip install -e examples/place_primitive)")


def _cli(*args, hide_plugins: bool = False):
    """The CLI in a subprocess; with `hide_plugins`, as in an environment without any plugin
    distribution (the entry-point group reads empty, before extretarget is imported)."""
    code = ("import sys, importlib.metadata as m\n"
            "if sys.argv[1] == 'hide':\n"
            "    real = m.entry_points\n"
            "    m.entry_points = lambda **kw: () if kw.get('group') == 'extretarget.primitives' else real(**kw)\n"
            "sys.argv = ['extretarget'] + sys.argv[2:]\n"
            "from extretarget.cli import app\n"
            "app()\n")
    return subprocess.run([sys.executable, "-c", code, "hide" if hide_plugins else "keep", *map(str, args)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("command", [["validate", DEMO], ["retarget", DEMO, SCENE, "-o", "PLAN"],
                                     ["execute", DEMO, SCENE]])
def test_without_the_plugin_the_demo_fails_on_one_line_naming_the_primitive_and_the_group(command, tmp_path):
    command = [tmp_path / "plan.yaml" if a == "PLAN" else a for a in command]
    r = _cli(*command, hide_plugins=True)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    # the file and line of the label, the label, and where plugins come from
    assert f"{DEMO}:7: primitives: unknown primitive 'place'" in lines[0], lines[0]
    assert "entry-point group 'extretarget.primitives'" in lines[0], lines[0]


@needs_plugin
def test_the_registry_loads_place_from_its_distribution():
    from extretarget.primitives import REGISTRY

    place = REGISTRY["place"]
    assert place.source == "extretarget-place"
    assert place.from_previous_contact and place.robot_object == "grasp"
    assert place.object_env == ("ground",)


@needs_plugin
def test_the_plan_keeps_the_grasp_goal_in_the_air_and_puts_the_place_goal_on_the_ground():
    from extretarget import geometry
    from extretarget.formats import load_demo, load_scene
    from extretarget.retarget.plan import build_plan

    scene = load_scene(SCENE)
    plan = build_plan(load_demo(DEMO), scene)
    push, pivot, grasp, place = plan.steps
    # the grasp ends holding the object: its goal is the pivot goal lifted as in the demo (10 cm),
    # not snapped back onto the ground, and it names no object-environment contact
    assert grasp.contacts.object_env == []
    lift = grasp.goal.X.translation - pivot.goal.X.translation
    assert abs(lift[2] - 0.10) < 1e-3 and np.linalg.norm(lift[:2]) < 1e-3
    # place keeps the grasp's hand contact (no retarget_q) and ends resting on the ground, clear
    # of the wall, moved as the demo's place segment moved (its 20 cm x 20 cm turned with the wall)
    assert place.robot_q is None and place.contacts.object_env == ["ground"]
    X = place.goal.X
    assert abs(X.translation[2] - geometry.rest_height(X.rotation, scene.object.corners_O)) < 1e-6
    assert scene.wall_clearance(X) > 0.05
    moved = X.translation[:2] - grasp.goal.X.translation[:2]
    assert abs(np.linalg.norm(moved) - 0.2 * np.sqrt(2)) < 0.01


@needs_plugin
def test_a_push_pivot_grasp_place_trial_executes_like_any_other(tmp_path):
    out = tmp_path / "trial.json"
    r = _cli("execute", DEMO, SCENE, "--seed", "0", "-o", out)
    assert r.returncode == 0, r.stdout + r.stderr
    trial = json.loads(out.read_text())
    assert trial["success"], trial["failure_reason"]
    assert [s["primitive"] for s in trial["steps"]] == ["push", "pivot", "grasp", "place"]
    place = trial["steps"][-1]
    assert place["success"] and place["final_pos_err"] < 0.02
