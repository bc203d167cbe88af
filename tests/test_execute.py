"""Algorithm 1 end to end on the sim backend, and its failure paths (failed trials, not crashes)."""

from dataclasses import replace
from pathlib import Path

import pytest
import yaml

from extretarget import execute
from extretarget.formats import dump_yaml, load_demo, load_scene, to_yaml_dict
from extretarget.primitives import REGISTRY
from extretarget.retarget.plan import build_plan

ROOT = Path(__file__).resolve().parents[1]
DEMO = ROOT / "demos" / "grasping_pivot.yaml"
SCENE = ROOT / "scenes" / "grasping_pivot_test.yaml"


def test_pivot_grasp_task_succeeds_end_to_end():
    r = execute.run_trial(DEMO, SCENE, seed=0)
    assert r.success, r.failure_reason
    assert [s.primitive for s in r.steps] == ["pivot", "grasp"]
    assert all(s.success for s in r.steps)
    assert r.steps[0].final_pos_err < 0.02 and r.steps[0].final_rot_err_deg < 15
    assert r.sim_time > 5 and r.wall_time > 0


def test_infeasible_plan_is_a_failed_trial(tmp_path):
    data = yaml.safe_load(SCENE.read_text())
    data["wall"]["x"] = 1.4            # far beyond the arm's reach: no antipodal contact
    data["initial_pose"]["xyz"][0] = 1.295
    scene = tmp_path / "far.yaml"
    scene.write_text(yaml.safe_dump(data))
    r = execute.run_trial(DEMO, scene)
    assert not r.success
    assert r.failed_primitive == "pivot"
    assert "infeasible" in r.failure_reason or "retarget_q" in r.failure_reason


def test_object_knocked_off_is_a_failed_trial(monkeypatch):
    import numpy as np
    import pinocchio as pin
    from dataclasses import replace

    def fling(ex, *args):       # the world flings the object 3 m away as the pivot's relocation starts
        ex.backend.set_object_pose(pin.SE3(np.eye(3), np.array([3.0, 0.0, 0.03])))
        ex.drive(execute.hold(ex.io, 0.02))

    monkeypatch.setattr(execute, "relocate", fling)
    r = execute.run_trial(DEMO, SCENE)
    assert not r.success and r.failed_primitive == "pivot"
    assert "knocked off" in r.failure_reason


def test_unreachable_goal_fails_the_primitive(tmp_path, monkeypatch):
    demo = ROOT / "demos" / "avoidance.yaml"
    # Without the obstacle: pushing toward the goal out of reach, the hand would press on it (a
    # collision, which ends the trial before the push's time limit).
    data = yaml.safe_load((ROOT / "scenes" / "avoidance_test.yaml").read_text())
    data.pop("obstacles")
    scene = tmp_path / "open.yaml"
    scene.write_text(yaml.safe_dump(data))
    plan = build_plan(load_demo(demo), load_scene(scene))
    plan.steps[0].goal.xyz = [0.3, 1.6, 0.03]          # 1.6 m to the side: out of reach
    path = tmp_path / "plan.yaml"
    dump_yaml(to_yaml_dict(plan), path)
    monkeypatch.setitem(REGISTRY, "push", replace(REGISTRY["push"], time_limit=5.0))
    r = execute.run_trial(demo, scene, plan=path)
    assert not r.success and r.failed_primitive == "push"
    assert "did not reach" in r.failure_reason
    assert len(r.steps) == 1 and not r.steps[0].success


def test_unknown_push_controller_is_bad_input():
    with pytest.raises(ValueError, match="push controller"):
        execute.run_trial(DEMO, SCENE, push="telepathic")


@pytest.mark.parametrize("args, says", [
    (["--push-policy", "policies/push.npz"], "--push-policy needs --push learned"),
    (["--push", "learned", "--push-policy", "none.npz"], "--push-policy: policy not found: none.npz"),
])
def test_execute_push_policy_bad_options_exit_2_in_one_line(args, says, tmp_path):
    from typer.testing import CliRunner

    from extretarget.cli import app

    out = tmp_path / "trial.json"
    res = CliRunner().invoke(app, ["execute", str(DEMO), str(SCENE), *args, "-o", str(out)])
    assert res.exit_code == 2 and says in " ".join(res.output.split()) and "Traceback" not in res.output, res.output
    assert not out.exists()


def test_a_trials_trace_has_a_row_per_tick_from_the_executor(tmp_path):
    """`run_trial(trace=)`: one row per control tick (the sim time's), labelled with the step that
    ran it, the object as the policy saw it, and a header a viewer needs no other file for."""
    import numpy as np

    from extretarget.trace import Trace, load_trace

    trace = Trace()
    r = execute.run_trial(DEMO, SCENE, seed=3, pose_noise=(0.005, 2.0), trace=trace)
    assert r.success, r.failure_reason
    trace.save(tmp_path / "t.npz")
    cols = load_trace(tmp_path / "t.npz").columns()
    dt = 1.0 / 60.0
    assert len(cols["t"]) == round(r.sim_time / dt)
    assert np.allclose(np.diff(cols["t"]), dt)
    # the steps in order, each preceded by its relocation, then the task goal's hold
    runs = [p for i, p in enumerate(cols["primitive"]) if i == 0 or p != cols["primitive"][i - 1]]
    assert runs == ["move_robot_to", "pivot", "move_robot_to", "grasp", "task_goal"]
    for k, st in enumerate(r.steps):
        assert np.sum(cols["step"] == k) * dt <= st.sim_time + 1e-9
    # noisy observations: the observed pose is not the true one, but near it
    err = np.linalg.norm(cols["obj_xyz"] - cols["true_obj_xyz"], axis=1)
    assert 0.0 < np.median(err) < 0.02
    assert set(cols["cmd_kind"]) == {"cartesian", "joint", "hold"}
    joint = cols["cmd_kind"] == "joint"
    assert np.isfinite(cols["cmd_q"][joint]).all() and np.isfinite(cols["cmd_xyz"][joint]).all()
    meta = load_trace(tmp_path / "t.npz").meta
    assert [g["primitive"] for g in meta["goals"]] == ["pivot", "grasp"] and meta["seed"] == 3
    assert meta["scene"]["name"] and meta["robot_model"] == "panda"
