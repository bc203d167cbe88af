"""Segmentation on synthetic tracks with known switches (the demonstrator's script, no physics):
switch times within 0.25 s and the right labels, clean and with 3 mm / 2 deg tracker noise and 10%
dropped samples; disagreements with the user's labels are reported; impossible requests fail."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from extretarget.cli import app
from extretarget.demos import record, segment
from extretarget.formats import load_demo, load_scene

from conftest import DEMOS, SCENES

TASK_SCENES = {
    "avoidance": "avoidance_demo", "storage": "storage_demo", "grasping_pivot": "grasping_pivot_demo",
    "grasping": "grasping_demo", "retrieval": "retrieval_demo", "grasping_short": "grasping_short_demo",
}
NOISY = ((0.003, 2.0), 0.1)


def _track(task, noise=(0.0, 0.0), drop=0.0, seed=0):
    scene = load_scene(SCENES / f"{TASK_SCENES[task]}.yaml")
    t, xyz, quat, truth = record.scripted_track(scene, task)
    return scene, record.corrupt(t, xyz, quat, noise, drop, seed), truth


@pytest.mark.parametrize("task", list(TASK_SCENES))
@pytest.mark.parametrize("noisy, seeds", [(False, [0]), (True, [0, 1, 2])], ids=["clean", "noisy"])
def test_switches_and_labels(task, noisy, seeds):
    for seed in seeds:
        scene, track, truth = _track(task, *(NOISY if noisy else ((0.0, 0.0), 0.0)), seed=seed)
        res = segment.segment_track(*track, scene)
        assert res.proposed == list(record.TASKS[task]), (seed, [g.reason for g in res.segments])
        assert len(res.switch_times) == len(truth)
        assert np.max(np.abs(np.subtract(res.switch_times, truth))) < 0.25
        assert res.disagreements == []


def test_disagreement_is_reported_and_user_labels_kept():
    scene, track, truth = _track("grasping", *NOISY)
    res = segment.segment_track(*track, scene, labels=["push", "push", "grasp"])
    assert res.primitives == ["push", "push", "grasp"]
    assert res.proposed == ["push", "pivot", "grasp"]
    assert len(res.disagreements) == 1 and res.disagreements[0].startswith("segment 2")
    assert "pivot" in res.disagreements[0]


def test_extra_pause_inside_a_primitive_is_not_a_switch():
    """More motions than labels: the longest rests are the switches, the short pause is ignored."""
    scene = load_scene(SCENES / "avoidance_demo.yaml")
    params = record.TaskParams()
    first, second = record.plan_task(scene, "avoidance", params)
    # The first push stops for 0.5 s half way (a human readjusting the grip), then goes on.
    mid = record.pin.SE3(first.X0.rotation, 0.5 * (first.X0.translation + first.X1.translation))
    halves = [record._linear("push", first.X0, mid, params), record._linear("push", mid, first.X1, params)]
    t0 = params.lead_s
    starts = [t0, t0 + halves[0].duration + 0.5]
    starts.append(starts[1] + halves[1].duration + params.pause_s)
    truth = starts[2] - 0.5 * params.pause_s
    script = record.Script([*halves, second], starts, starts[2] + second.duration + params.lead_s)
    t = np.arange(0.0, script.end, 1 / 30)
    xyz, quat, _ = script.poses(t)
    free = segment.segment_track(t, xyz, quat, scene)
    assert free.proposed == ["push", "push", "push"]
    res = segment.segment_track(t, xyz, quat, scene, labels=["push", "push"])
    assert abs(res.switch_times[0] - truth) < 0.25
    assert any("pauses inside a primitive" in n for n in res.notes)


def test_too_few_rests_for_the_labels():
    scene, track, _ = _track("grasping")
    with pytest.raises(segment.SegmentationError, match="found 3 motion"):
        segment.segment_track(*track, scene, labels=["push", "pivot", "pull", "grasp"])


def _keyframe_demo(name: str, tmp_path):
    """A keyframe-only copy of a shipped demo: samples at t = 0, at every switch and at the end."""
    import yaml
    demo = load_demo(DEMOS / f"{name}.yaml")
    poses = demo.switch_poses()
    data = yaml.safe_load((DEMOS / f"{name}.yaml").read_text())
    data["scene"] = str((DEMOS / data["scene"]).resolve())
    data["trajectory"] = {"t": [0.0, *demo.switch_times, demo.trajectory.t[-1]],
                          "xyz": [p.xyz for p in poses], "quat_xyzw": [p.quat_xyzw for p in poses]}
    path = tmp_path / f"{name}_keyframes.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_keyframe_demo_is_refused(tmp_path):
    demo = load_demo(_keyframe_demo("grasping", tmp_path))
    with pytest.raises(segment.SegmentationError, match="full pose track"):
        segment.segment_demo(demo, demo.scene_model)


def test_still_object_is_refused():
    scene = load_scene(SCENES / "grasping_demo.yaml")
    t = np.arange(0, 5, 1 / 30)
    xyz = np.repeat([scene.initial_pose.xyz], len(t), axis=0)
    quat = np.repeat([scene.initial_pose.quat_xyzw], len(t), axis=0)
    with pytest.raises(segment.SegmentationError, match="never moves"):
        segment.segment_track(*record.corrupt(t, xyz, quat, (0.003, 2.0), 0.1, 0), scene)


def test_segment_cli_fills_an_unsegmented_demo(tmp_path):
    """A raw track without labels or switch times: segment proposes both and writes a valid demo."""
    scene, (t, xyz, quat), truth = _track("storage", *NOISY)
    raw = tmp_path / "raw.yaml"
    import yaml
    raw.write_text(yaml.safe_dump({"name": "raw", "scene": str(SCENES / "storage_demo.yaml"),
                                   "trajectory": {"t": t.tolist(), "xyz": xyz.tolist(),
                                                  "quat_xyzw": quat.tolist()}}))
    out = tmp_path / "out.yaml"
    res = CliRunner().invoke(app, ["segment", str(raw), "-o", str(out)])
    assert res.exit_code == 0, res.output
    demo = load_demo(out)
    assert demo.primitives == ["push", "pivot", "pull"]
    assert np.max(np.abs(np.subtract(demo.switch_times, truth))) < 0.25
    # Without -o nothing is written; --strict fails on a disagreement.
    wrong = tmp_path / "wrong.yaml"
    data = yaml.safe_load(out.read_text())
    data["primitives"] = ["push", "pivot", "push"]
    wrong.write_text(yaml.safe_dump(data))
    res = CliRunner().invoke(app, ["segment", str(wrong), "--strict"])
    assert res.exit_code == 1 and "disagreement" in res.output
    res = CliRunner().invoke(app, ["segment", str(_keyframe_demo("storage", tmp_path))])
    assert res.exit_code == 2 and "full pose track" in res.output


def test_tracker_glitches_and_gaps():
    """Single-sample jumps (10 cm / 30 deg) and a 0.4 s gap inside a rest change nothing."""
    scene, (t, xyz, quat), truth = _track("retrieval", *NOISY, seed=4)
    rng = np.random.default_rng(0)
    xyz, quat = xyz.copy(), quat.copy()
    for i in rng.choice(np.arange(5, len(t) - 5), 4, replace=False):
        xyz[i] += [0.1, -0.05, 0.02]
        quat[i] = (record.Rotation.from_rotvec([0.5, 0, 0]) * record.Rotation.from_quat(quat[i])).as_quat()
    keep = np.abs(t - truth[1]) > 0.2
    res = segment.segment_track(t[keep], xyz[keep], quat[keep], scene)
    assert res.proposed == ["pull", "push", "pivot", "grasp"]
    assert np.max(np.abs(np.subtract(res.switch_times, truth))) < 0.25
