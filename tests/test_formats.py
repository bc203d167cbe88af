"""File formats: the FORMATS.md examples load and mean what they say, every format round-trips,
and malformed inputs give one-line errors naming file, field and line."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from extretarget.formats import (FormatError, GoalBall, LiftedGoal, PoseGoal, RegionGoal, catalogue,
                                 dump_yaml, load_any, load_demo, load_plan, load_scene, to_yaml_dict)

from conftest import DEMOS, SCENES

FORMATS_SCENE = """\
name: grasping-test                # required, free text id
description: Occluded grasping, test wall of paper Table I   # optional
robot:                             # optional; these are the defaults
  model: panda                     # built-in Franka Panda + Franka Hand
  home_q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # 7 arm joints, rad
ground:
  friction: 0.5
wall:                              # optional: a scene may have no wall
  x: 0.775                         # world x of the centre of the robot-facing face, m
  y: 0.0                           # world y of that centre (default 0)
  yaw_deg: -8.5                    # about world z; 0 = face parallel to world y, facing -x
  length: 1.015
  height: 0.10
  thickness: 0.03                  # extends away from the robot, behind the face
  friction: 0.5
obstacles:                         # optional list of fixed boxes standing on the ground
  - name: obstacle2
    size: [0.185, 0.235, 0.140]    # x, y, z extents at yaw 0, m
    xy: [0.30, 0.33]               # world x, y of the geometric centre
    yaw_deg: 0
object: cracker                    # a catalogue name, or an inline object (below)
initial_pose: {xyz: [0.45, -0.10, 0.03], rpy_deg: [0, 0, 20]}
goal:                              # optional; how success of the whole task is judged
  kind: lifted                     # lifted | pose | region
  height: 0.05                     # lifted: object raised this far above its rest height, held 1 s
"""

FORMATS_DEMO = """\
name: grasping-demo
scene: scene.yaml                        # the demo environment and demo object
primitives: [push, pivot, grasp]         # one label per segment, in order
switch_times: [0.02, 0.05]               # s; len == len(primitives) - 1; strictly increasing
trajectory:
  t: [0.0, 0.033, 0.067]                 # s, strictly increasing, starts at 0
  xyz: [[0.45, -0.10, 0.03], [0.451, -0.10, 0.03], [0.452, -0.10, 0.03]]
  quat_xyzw: [[0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1]]
source:                                  # optional provenance
  kind: sim                              # sim | tracker | handwritten
  notes: recorded with record-demo --from-sim
"""


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def test_formats_scene_example_means_what_it_says(tmp_path):
    s = load_scene(write(tmp_path, "scene.yaml", FORMATS_SCENE))
    assert s.object.name == "cracker" and s.object.extents.tolist() == pytest.approx([0.158, 0.21, 0.06])
    q_expected = Rotation.from_euler("xyz", [0, 0, 20], degrees=True).as_quat()
    assert np.allclose(s.initial_pose.quat_xyzw, q_expected)
    # yaw -8.5 deg: the face normal points toward the robot, turned by the yaw
    assert np.allclose(s.wall.normal_W, [-math.cos(math.radians(-8.5)), -math.sin(math.radians(-8.5)), 0])
    # the wall box extends away from the robot behind the face
    assert s.wall.X_WB.translation[0] > s.wall.x
    assert s.obstacles[0].X_WB.translation.tolist() == pytest.approx([0.30, 0.33, 0.07])
    assert isinstance(s.goal, LiftedGoal) and s.goal.height == 0.05


def test_formats_other_goal_kinds(tmp_path):
    base = FORMATS_SCENE.split("goal:")[0]
    g = load_scene(write(tmp_path, "a.yaml", base + "goal: {kind: pose, xyz: [0.5, 0.2, 0.03], yaw_deg: 90, "
                                                  "pos_tol: 0.03, rot_tol_deg: 15}\n")).goal
    assert isinstance(g, PoseGoal) and g.yaw_deg == 90 and g.pos_tol == 0.03
    g = load_scene(write(tmp_path, "b.yaml", base + "goal: {kind: region, min: [0.60, 0.20, 0.0], "
                                                  "max: [0.78, 0.45, 0.2]}\n")).goal
    assert isinstance(g, RegionGoal) and g.max == [0.78, 0.45, 0.2]


def test_formats_inline_object_box_and_mesh(tmp_path):
    import trimesh
    trimesh.creation.box(extents=[0.1, 0.2, 0.04]).export(tmp_path / "mybox.obj")
    base = FORMATS_SCENE.replace("object: cracker                    # a catalogue name, or an inline object (below)\n", "")
    base = base.replace("initial_pose: {xyz: [0.45, -0.10, 0.03]", "initial_pose: {xyz: [0.45, -0.10, 0.02]")
    s = load_scene(write(tmp_path, "box.yaml", base + textwrap.dedent("""\
        object:
          name: mybox
          box: [0.16, 0.21, 0.04]
          mass: 0.41
          friction: 0.5
          class: standard
        """)))
    assert s.object.object_class == "standard" and s.object.mass == 0.41
    s = load_scene(write(tmp_path, "mesh.yaml", base + "object: {name: m, mesh: mybox.obj, mass: 0.2}\n"))
    assert np.allclose(s.object.extents, [0.1, 0.2, 0.04])          # the mesh path is relative to the file


def test_formats_demo_example(tmp_path):
    write(tmp_path, "scene.yaml", FORMATS_SCENE)
    d = load_demo(write(tmp_path, "demo.yaml", FORMATS_DEMO))
    assert d.primitives == ["push", "pivot", "grasp"] and d.scene_model.name == "grasping-test"
    poses = d.switch_poses()
    assert len(poses) == 4
    # the pose at a switch time is interpolated between samples
    assert poses[1].xyz[0] == pytest.approx(0.45 + 0.001 * 0.02 / 0.033)


@pytest.mark.parametrize("path", sorted(SCENES.glob("*.yaml")) + sorted(DEMOS.glob("*.yaml")),
                         ids=lambda p: p.name)
def test_round_trip_shipped_files(path, tmp_path):
    model = load_any(path)
    out = tmp_path / path.name
    data = to_yaml_dict(model)
    if "scene" in data and isinstance(data["scene"], str):      # demo: keep its scene reachable
        data["scene"] = str((path.parent / data["scene"]).resolve())
    dump_yaml(data, out)
    again = load_any(out)
    a, b = to_yaml_dict(model), to_yaml_dict(again)
    if "trajectory" in a:                                        # demo: compare the scenes loaded
        assert a.pop("scene") != b.pop("scene") and model.scene_model == again.scene_model
    assert a == b


def test_round_trip_plan(tmp_path):
    text = """\
    demo: demos/grasping.yaml
    scene: scenes/grasping_test.yaml
    retarget_x: true
    steps:
      - primitive: push
        start: {xyz: [0.45, -0.1, 0.03], quat_xyzw: [0, 0, 0, 1]}
        goal:  {xyz: [0.64, -0.1, 0.03], quat_xyzw: [0, 0, 0, 1], pos_tol: 0.02, rot_tol_deg: 15}
        contacts: {object_env: [ground, wall], robot_object: none}
        robot_q: null
        residuals: {wall_mm: 0.1, ground_mm: 0.0}
        solve_ms: 3.1
    diagnostics: {total_solve_ms: 9.8, restarts: 0}
    """
    plan = load_plan(write(tmp_path, "plan.yaml", text))
    assert plan.steps[0].contacts.robot_object == "none" and plan.steps[0].robot_q is None
    assert isinstance(plan.steps[0].goal, GoalBall)
    dump_yaml(to_yaml_dict(plan), tmp_path / "again.yaml")
    assert load_plan(tmp_path / "again.yaml") == plan


def test_trial_result_round_trip():
    from extretarget.formats import StepResult, TrialResult
    t = TrialResult(scene="s", demo="d", object="cracker", success=False, failure_reason="timeout",
                    failed_primitive="pivot", steps=[StepResult(primitive="pivot", success=False)])
    assert TrialResult.model_validate_json(t.model_dump_json()) == t


def test_catalogue_object_classes():
    """Standard: ungraspable flat, graspable pivoted, taller than the wall standing. Short: no taller
    than the 0.10 m wall standing. Impossible: no extent the 0.08 m hand can close across."""
    objects = catalogue()
    assert len(objects) == 13
    for o in objects.values():
        a, b, c = o.extents                       # lying flat: a, b horizontal, c thickness
        if o.object_class == "standard":
            assert min(a, b) > 0.08 and c < 0.08 - 0.005 and min(a, b) >= 0.14
            assert 0.12 <= o.mass <= 0.40
        elif o.object_class == "short":
            assert 0.08 < min(a, b) and max(a, b) <= 0.10 and c < 0.08 - 0.005
        else:
            assert min(o.extents) > 0.08
    assert sorted(n for n, o in objects.items() if o.object_class == "standard") == sorted(
        ["cracker", "cereal", "cocoa", "flapjack", "oat", "seasoning", "wafer"])


# --------------------------------------------------------------------------- malformed inputs
SCENE_OK = "name: s\nwall: {x: 0.75}\nobject: cracker\ninitial_pose: {xyz: [0.45, 0.0, 0.03], rpy_deg: [0, 0, 0]}\n"
DEMO_OK = ("name: d\nscene: scene.yaml\nprimitives: [push, pivot]\nswitch_times: [1.0]\n"
           "trajectory:\n  t: [0.0, 1.0, 2.0]\n  xyz: [[0.4, 0, 0.03], [0.5, 0, 0.03], [0.6, 0, 0.03]]\n"
           "  quat_xyzw: [[0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1]]\n")

MALFORMED = [
    # (id, kind, text, field, line, message fragment)
    ("yaml-syntax", "scene", "name: s\nwall: {x: 0.75\nobject: cracker\n", "", 3, "invalid YAML"),
    ("empty", "scene", "", "", 1, "empty"),
    ("not-a-mapping", "scene", "- a\n- b\n", "", 1, "mapping"),
    ("missing-name", "scene", SCENE_OK.replace("name: s\n", ""), "name", 1, "Field required"),
    ("unknown-key", "scene", SCENE_OK + "colour: red\n", "colour", 5, "unknown key"),
    ("typo-nested", "scene", SCENE_OK.replace("{x: 0.75}", "{x: 0.75, yaww_deg: 3}"), "wall.yaww_deg", 2, "unknown key"),
    ("duplicate-key", "scene", SCENE_OK + "name: t\n", "name", 5, "duplicate key"),
    ("bad-number", "scene", SCENE_OK.replace("x: 0.75", "x: far"), "wall.x", 2, "valid number"),
    ("unknown-object", "scene", SCENE_OK.replace("cracker", "crackr"), "object", 3, "unknown catalogue object"),
    ("quat-norm", "scene", SCENE_OK.replace("rpy_deg: [0, 0, 0]", "quat_xyzw: [0, 0, 0, 0.9]"), "initial_pose", 4, "norm"),
    ("both-orientations", "scene", SCENE_OK.replace("rpy_deg: [0, 0, 0]", "rpy_deg: [0, 0, 0], quat_xyzw: [0, 0, 0, 1]"),
     "initial_pose", 4, "exactly one"),
    ("xyz-length", "scene", SCENE_OK.replace("[0.45, 0.0, 0.03]", "[0.45, 0.0]"), "initial_pose.xyz", 4, "at least 3"),
    ("obstacle-size", "scene", SCENE_OK + "obstacles:\n  - {size: [0.1, -0.2, 0.1], xy: [0.3, 0.3]}\n",
     "obstacles[0].size[1]", 6, "greater than 0"),
    ("floating-object", "scene", SCENE_OK.replace("0.03]", "0.10]"), "initial_pose", 4, "rest on the ground"),
    ("object-in-wall", "scene", SCENE_OK.replace("[0.45, 0.0, 0.03]", "[0.72, 0.0, 0.03]"), "initial_pose", 4, "penetrates the wall"),
    ("goal-kind", "scene", SCENE_OK + "goal: {kind: lifed}\n", "goal", 5, "lifed"),
    ("region-order", "scene", SCENE_OK + "goal: {kind: region, min: [1, 0, 0], max: [0, 1, 1]}\n", "goal", 5, "below max"),
    ("inline-object-no-shape", "scene", SCENE_OK.replace("object: cracker", "object: {name: b, mass: 0.2}"),
     "object", 3, "box or mesh"),
    ("mesh-missing", "scene", SCENE_OK.replace("object: cracker", "object: {name: b, mesh: nope.obj, mass: 0.2}"),
     "object.mesh", 3, "not found"),
    ("unknown-primitive", "demo", DEMO_OK.replace("[push, pivot]", "[push, pivott]"), "primitives", 3, "unknown primitive"),
    ("switch-count", "demo", DEMO_OK.replace("switch_times: [1.0]", "switch_times: [1.0, 1.5]"), "switch_times", 4, "switch_times needs 1"),
    ("time-not-increasing", "demo", DEMO_OK.replace("t: [0.0, 1.0, 2.0]", "t: [0.0, 1.0, 0.5]"), "trajectory", 6, "strictly increasing"),
    ("time-not-from-zero", "demo", DEMO_OK.replace("t: [0.0, 1.0, 2.0]", "t: [0.5, 1.0, 2.0]"), "trajectory", 6, "start at 0"),
    ("lengths-differ", "demo", DEMO_OK.replace("[0.6, 0, 0.03]]", "]").replace(", ]", "]"), "trajectory", 6, "same length"),
    ("nan", "demo", DEMO_OK.replace("[0.5, 0, 0.03]", "[.nan, 0, 0.03]"), "trajectory", 6, "finite"),
    ("switch-outside", "demo", DEMO_OK.replace("switch_times: [1.0]", "switch_times: [2.5]"), "switch_times", 4, "inside the trajectory"),
    ("scene-missing", "demo", DEMO_OK.replace("scene: scene.yaml", "scene: nowhere.yaml"), "scene", 2, "scene file not found"),
    ("plan-no-steps", "plan", "demo: d\nscene: s\nsteps: []\n", "steps", 3, "at least 1"),
    ("plan-robot-q", "plan", "demo: d\nscene: s\nsteps:\n  - primitive: push\n    start: {xyz: [0, 0, 0], quat_xyzw: [0, 0, 0, 1]}\n"
     "    goal: {xyz: [0, 0, 0], quat_xyzw: [0, 0, 0, 1]}\n    robot_q: [0, 0, 0]\n", "steps[0].robot_q", 7, "at least 8"),
]


@pytest.mark.parametrize("case", MALFORMED, ids=[c[0] for c in MALFORMED])
def test_malformed_input_names_file_field_and_line(case, tmp_path):
    _, kind, text, field, line, fragment = case
    write(tmp_path, "scene.yaml", SCENE_OK)
    path = write(tmp_path, f"bad_{kind}.yaml", text)
    loader = {"scene": load_scene, "demo": load_demo, "plan": load_plan}[kind]
    with pytest.raises(FormatError) as err:
        loader(path)
    e = err.value
    msg = str(e)
    assert "\n" not in msg and msg.startswith(str(path))
    assert e.field == field, msg
    assert e.line == line, msg
    assert fragment in msg, msg


def test_validate_cli_exit_codes(tmp_path):
    from typer.testing import CliRunner

    from extretarget.cli import app
    good = SCENES / "grasping_test.yaml"
    bad = write(tmp_path, "bad.yaml", SCENE_OK.replace("x: 0.75", "x: far"))
    runner = CliRunner()
    ok = runner.invoke(app, ["validate", str(good), str(DEMOS / "grasping.yaml")])
    assert ok.exit_code == 0, ok.output
    res = runner.invoke(app, ["validate", str(good), str(bad)])
    assert res.exit_code == 2
    assert "Traceback" not in res.output and f"{bad}:2: wall.x:" in " ".join(res.output.split())


def test_validate_checks_experiment_suites(tmp_path):
    from typer.testing import CliRunner

    from extretarget.cli import app
    runner = CliRunner()
    suites = SCENES / "suites"
    ok = runner.invoke(app, ["validate", *map(str, sorted(suites.glob("*.yaml")))])
    assert ok.exit_code == 0 and ok.output.count("(suite)") == len(list(suites.glob("*.yaml"))), ok.output
    bad = write(tmp_path, "suite.yaml", "name: s\ncells:\n  - {name: a, demo: none.yaml, scene: none.yaml, "
                                        "objects: [cracker], push: learnt}\n")
    res = runner.invoke(app, ["validate", str(bad)])
    out = " ".join(res.output.split())
    assert res.exit_code == 2 and "Traceback" not in res.output and f"{bad}:3: cells[0]" in out, res.output
