"""The composition demos of issue 28 (push-pivot; push-push-pivot-grasp around an obstacle onto the
wall) and their suite: the files validate, segmentation agrees with the labels, the scripted
demonstrator refuses a scene without room, and one tuning-split trial of each cell retargets."""

import numpy as np
import pytest

from conftest import DEMOS, ROOT, SCENES
from extretarget import geometry
from extretarget.demos import record, segment
from extretarget.families import apply_variant
from extretarget.formats import load_demo, load_scene
from extretarget.formats.models import Obstacle
from extretarget.report.suite import load_suite, plan_trials
from extretarget.retarget.plan import Retargeter

SUITE = ROOT / "scenes/suites/composition.yaml"
DEMO_NAMES = {"push_pivot": ["push", "pivot"], "push_push_pivot_grasp": ["push", "push", "pivot", "grasp"]}


@pytest.mark.parametrize("name", DEMO_NAMES)
def test_demo_segments_as_labelled(name):
    demo = load_demo(DEMOS / f"{name}.yaml")
    assert demo.primitives == DEMO_NAMES[name] and demo.primitives == list(record.TASKS[name])
    res = segment.segment_demo(demo, demo.scene_model, use_labels=False)
    assert res.proposed == demo.primitives and not res.disagreements
    assert np.allclose(res.switch_times, demo.switch_times, atol=0.25)
    # the test scene is another scene than the demo's
    assert load_scene(SCENES / f"{name}_test.yaml").model_dump() != demo.scene_model.model_dump()


def test_around_to_wall_needs_room_behind_the_obstacle():
    scene = load_scene(SCENES / "push_push_pivot_grasp_demo.yaml")
    strokes = record.plan_task(scene, "push_push_pivot_grasp")
    wall, ob = scene.wall, scene.obstacles[0]
    first, second = strokes[0].X1, strokes[1].X1
    # leg 1 stops short of the wall, past the obstacle; leg 2 ends flush, level with the obstacle
    assert scene.wall_clearance(first) > 0.01
    assert scene.wall_clearance(second) == pytest.approx(record.TaskParams().wall_gap, abs=1e-6)
    assert (second.translation - ob.X_WB.translation) @ wall.tangent_W == pytest.approx(0.0, abs=1e-6)
    # the direct push would cross the obstacle: the demo goes around it
    direct = record._linear("push", scene.initial_pose.X, second, record.TaskParams())
    assert record._collides(direct, segment._Fixtures(scene.model_copy(update={"wall": None})), 0.0)
    # an obstacle 10 cm from the wall leaves the object no way behind it
    near = Obstacle.model_validate({**ob.model_dump(), "xy": [wall.x - 0.10 - ob.size[0] / 2, ob.xy[1]]})
    with pytest.raises(record.DemonstratorError, match="does not fit between"):
        record.plan_task(scene.model_copy(update={"obstacles": [near]}), "push_push_pivot_grasp")


def test_suite_splits_hold_20_drawn_scenes_per_cell():
    suite = load_suite(SUITE)
    for split, (lo, hi) in (("tuning", (0, 1000)), ("held_out", (9000, 10000))):
        trials = plan_trials(suite, split).trials
        for cell in DEMO_NAMES:
            mine = [t for t in trials if t.cell == cell]
            assert len(mine) == 20 and all(lo <= t.index < hi for t in mine)
            assert len({str(t.variant) for t in mine}) == 20          # 20 different scenes
    tuning = {t.seed for t in plan_trials(suite, "tuning").trials}
    assert tuning.isdisjoint(t.seed for t in plan_trials(suite, "held_out").trials)


@pytest.mark.parametrize("cell", DEMO_NAMES)
def test_a_tuning_trial_retargets(cell):
    trial = next(t for t in plan_trials(load_suite(SUITE), "tuning").trials if t.cell == cell)
    scene = apply_variant(load_scene(trial.scene).with_object(trial.object), trial.variant)
    demo = load_demo(trial.demo)
    plan = Retargeter(scene).plan(demo, seed=trial.seed)
    assert [s.primitive for s in plan.steps] == DEMO_NAMES[cell]
    pivot = next(i for i, s in enumerate(plan.steps) if s.primitive == "pivot")
    before, after = plan.steps[pivot].start.X, plan.steps[pivot].goal.X
    # the pivot starts flush against the drawn wall and ends standing on the ground against it,
    # turned 90 deg about the wall's tangent
    assert abs(scene.wall_clearance(before)) < 0.003 and abs(scene.wall_clearance(after)) < 0.003
    corners = scene.object.corners_O
    assert after.translation[2] == pytest.approx(geometry.rest_height(after.rotation, corners), abs=0.003)
    assert np.degrees(geometry.rotation_angle(before.rotation, after.rotation)) == pytest.approx(90.0, abs=5.0)
    if cell == "push_push_pivot_grasp":
        # the first push stops short of the wall; its goal is clear of the drawn obstacle
        waypoint = plan.steps[0].goal.X
        assert scene.wall_clearance(waypoint) > 0.01
        fx = segment._Fixtures(scene.model_copy(update={"wall": None}))
        assert all(d > 0.0 for _, d, _ in fx.distances(waypoint))
