"""The scripted demonstrator in PyBullet: every demo of the experiments records (each well under a
second), every switch state is freestanding, and `segment` recovers the true switches (within 0.25 s)
and labels from the recording, clean and with 3 mm / 2 deg noise and 10% dropped samples."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from extretarget.cli import app
from extretarget.demos import record, segment
from extretarget.formats import load_demo, load_scene

from conftest import SCENES

#: (task, demo scene) of every demo the Table I / Table II experiments need.
DEMOS = [
    ("avoidance", "avoidance_demo"), ("storage", "storage_demo"), ("grasping_pivot", "grasping_pivot_demo"),
    ("grasping", "grasping_demo"), ("retrieval", "retrieval_demo"), ("grasping_short", "grasping_short_demo"),
    ("grasping", "grasping_demo_oat"), ("grasping", "grasping_demo_salt"), ("grasping", "grasping_demo_coffee"),
    ("grasping", "grasping_demo_chocolate"),
]


@pytest.mark.parametrize("task, scene_name", DEMOS, ids=[s for _, s in DEMOS])
def test_recorded_demo_segments_back(task, scene_name):
    scene = load_scene(SCENES / f"{scene_name}.yaml")
    rec = record.record_sim(scene, task)
    assert rec.primitives == list(record.TASKS[task])
    assert max(rec.rest_drift) < 0.003                  # freestanding: still during every rest
    assert rec.max_track_err < 0.005                    # the hand carries the object along the script
    assert np.allclose(np.diff(rec.t), 1 / 30)
    for noise, drop in [((0.0, 0.0), 0.0), ((0.003, 2.0), 0.1)]:
        res = segment.segment_track(*record.corrupt(rec.t, rec.xyz, rec.quat, noise, drop, seed=1), scene)
        assert res.proposed == rec.primitives, [g.reason for g in res.segments]
        assert np.max(np.abs(np.subtract(res.switch_times, rec.switch_times))) < 0.25


def test_end_states_match_the_task():
    scene = load_scene(SCENES / "grasping_demo.yaml")
    rec = record.record_sim(scene, "grasping")
    lowest = lambda k: np.min((record.geometry.se3(rec.xyz[k], rec.quat[k]).rotation @ scene.object.corners_O.T)[2]
                              + rec.xyz[k][2])
    assert lowest(-1) > 0.09                            # still held up at the end of the grasp
    i = int(np.searchsorted(rec.t, rec.switch_times[1]))
    up = record.geometry.se3(rec.xyz[i], rec.quat[i]).rotation.T @ [0, 0, 1]
    assert abs(up[1]) > 0.99                            # pivoted: the 21 cm axis is vertical
    assert scene.wall_clearance(record.geometry.se3(rec.xyz[i], rec.quat[i])) < 0.003


def test_cli_writes_a_valid_seeded_demo(tmp_path):
    args = ["record-demo", "--from-sim", str(SCENES / "storage_demo.yaml"), "--task", "storage",
            "--noise", "0.003,2", "--drop", "0.1", "--seed", "4"]
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    for out in (a, b):
        res = CliRunner().invoke(app, args + ["-o", str(out)])
        assert res.exit_code == 0, res.output
    assert a.read_text().replace("name: a", "") == b.read_text().replace("name: b", "")
    demo = load_demo(a)
    assert demo.primitives == ["push", "pivot", "pull"] and demo.source.kind == "sim"
    assert len(demo.switch_times) == 2


@pytest.mark.parametrize("args, words", [
    (["--from-sim", "SCENE:avoidance_demo", "--task", "dance"], "unknown task"),
    (["--from-sim", "SCENE:avoidance_demo"], "needs --task"),
    (["--from-sim", "SCENE:grasping_demo", "--task", "grasping_pivot"], "flush against the wall"),
    (["--from-sim", "SCENE:grasping_demo", "--task", "avoidance"], "needs a goal"),
    (["--from-sim", "SCENE:grasping_demo", "--task", "retrieval"], "does not start between"),
    (["--from-sim", "SCENE:grasping_demo", "--task", "grasping", "--noise", "3mm"], "--noise"),
    (["--task", "grasping"], "exactly one of"),
])
def test_cli_bad_requests_exit_2(tmp_path, args, words):
    args = [str(SCENES / f"{a[6:]}.yaml") if a.startswith("SCENE:") else a for a in args]
    res = CliRunner().invoke(app, ["record-demo", *args, "-o", str(tmp_path / "d.yaml")])
    assert res.exit_code == 2, res.output
    assert words in res.output and len([ln for ln in res.output.splitlines() if ln.strip()]) == 1


def test_no_wall_no_pivot():
    scene = load_scene(SCENES / "grasping_demo.yaml").model_copy(update={"wall": None})
    with pytest.raises(record.DemonstratorError, match="no wall"):
        record.plan_task(scene, "grasping")


@pytest.mark.benchmark
def test_acceptance_table():
    """The issue's acceptance table: `python -m pytest tests/test_record.py -m benchmark -s`."""
    seeds = range(20)
    print(f"\n{'demo':26s} {'primitives':28s} {'clean max|dt| s':>16s} {'noisy mean|dt| s':>17s} "
          f"{'noisy max|dt| s':>16s} {'labels ok':>10s}")
    worst = 0.0
    for task, scene_name in DEMOS:
        scene = load_scene(SCENES / f"{scene_name}.yaml")
        rec = record.record_sim(scene, task)
        errs, ok = {}, 0
        for seed in [None, *seeds]:
            noise, drop = ((0.0, 0.0), 0.0) if seed is None else ((0.003, 2.0), 0.1)
            res = segment.segment_track(*record.corrupt(rec.t, rec.xyz, rec.quat, noise, drop, seed or 0), scene)
            ok += res.proposed == rec.primitives
            errs[seed] = np.abs(np.subtract(res.switch_times, rec.switch_times))
        noisy = np.concatenate([errs[s] for s in seeds])
        worst = max(worst, float(np.max(noisy)), float(np.max(errs[None])))
        print(f"{scene_name:26s} {'-'.join(rec.primitives):28s} {np.max(errs[None]):16.3f} {np.mean(noisy):17.3f} "
              f"{np.max(noisy):16.3f} {ok:>6d}/{len(seeds) + 1}")
        assert ok == len(seeds) + 1
    assert worst < 0.25


@pytest.mark.parametrize("task, scene_name", [("grasping", "grasping_test"), ("grasping_short", "grasping_short_test")],
                         ids=["yawed wall", "short object"])
def test_task_geometry_follows_the_scene(task, scene_name):
    """The script takes the wall pose and object size from the scene: a wall yawed by -8.5 deg, a short
    object (camera) that stands no taller than the wall."""
    scene = load_scene(SCENES / f"{scene_name}.yaml")
    rec = record.record_sim(scene, task)
    assert max(rec.rest_drift) < 0.003
    i = int(np.searchsorted(rec.t, rec.switch_times[1]))
    X = record.geometry.se3(rec.xyz[i], rec.quat[i])
    assert abs(scene.wall_clearance(X)) < 0.003                 # pivoted flush against the wall
    res = segment.segment_track(*record.corrupt(rec.t, rec.xyz, rec.quat, (0.003, 2.0), 0.1, seed=2), scene)
    assert res.proposed == rec.primitives
    assert np.max(np.abs(np.subtract(res.switch_times, rec.switch_times))) < 0.25


def test_a_switch_state_that_is_not_freestanding_is_refused():
    """Let go of the object tilted 30 deg on one edge: it falls back during the rest."""
    scene = load_scene(SCENES / "grasping_demo.yaml")
    params = record.TaskParams()
    X0 = scene.initial_pose.X
    edge = record.Stroke("pivot", X0, X0, 2.0, (np.array([X0.translation[0] + 0.105, 0.02, 0.0]),
                                                np.array([0.0, 1.0, 0.0]), 0.06))
    tilt = lambda s: record.geometry.se3(*(a[0] for a in edge.poses(np.array([s]))))
    edge.X1 = tilt(1.0 / 3.0)
    part = record.Stroke("pivot", edge.X0, edge.X1, 2.0)
    back = record._linear("push", edge.X1, X0, params)
    script = record.schedule([part, back], params)
    with pytest.raises(record.DemonstratorError, match="after pivot the object is not freestanding"):
        record.play(scene, script, "tilt test")
