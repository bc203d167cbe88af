"""Issue 17: model-error perturbations, scene families, honest success criteria, transfer reports.

Physics here is short: a backend stepped for a fraction of a second, or trials whose controllers
are replaced by instant ones; the report tests use a fake trial function (no physics)."""

from __future__ import annotations

import json
import textwrap
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin
import pybullet as pb
import pytest
from typer.testing import CliRunner

from extretarget import execute, geometry
from extretarget.backends.contact_monitor import RobotCollision
from extretarget.backends.perturb import Perturbation
from extretarget.backends.sim import FINGER_LINKS, SimBackend
from extretarget.cli import app as main_app
from extretarget.families import SceneFamily, apply_variant, start_clear
from extretarget.formats import FormatError, StepResult, TrialResult, load_scene
from extretarget.primitives import REGISTRY
from extretarget.primitives.base import hand_down
from extretarget.primitives.policy import RUNNING, Command, CoroutinePolicy, Outcome, Status
from extretarget.report.runner import run_suite
from extretarget.report.suite import load_suite, plan_trials
from extretarget.report.tables import collect, show

ROOT = Path(__file__).resolve().parents[1]
PIVOT_DEMO = ROOT / "demos" / "grasping_pivot.yaml"
PIVOT_SCENE = ROOT / "scenes" / "grasping_pivot_test.yaml"
AVOID_SCENE = ROOT / "scenes" / "avoidance_test.yaml"


# ----------------------------------------------------------------------------------- perturbations
def test_perturb_parses_the_issue_example_and_rejects_bad_items():
    p = Perturbation.parse("friction=0.7,mass=1.3,size=0.005,latency=0.05,wall=0.01:2")
    assert p.friction == dict.fromkeys(("ground", "wall", "obstacles", "fingers"), 0.7)
    assert (p.mass, p.size, p.latency, p.wall, p.noise) == (1.3, (0.005,) * 3, 0.05, (0.01, 2.0), None)
    q = Perturbation.parse("friction=0.8,friction_fingers=1.2,noise=0.005:2,drop=0.1,size=0.001:0:-0.002")
    assert q.friction["fingers"] == 1.2 and q.friction["ground"] == 0.8
    assert q.size == (0.001, 0.0, -0.002) and q.noise == (0.005, 2.0) and q.drop == 0.1
    assert Perturbation.from_dict(p.as_dict()) == p and Perturbation.parse("").nominal
    for bad in ("friction", "viscosity=2", "mass=-1", "wall=0.01", "drop=1.0", "mass=heavy"):
        with pytest.raises(ValueError, match="--perturb"):
            Perturbation.parse(bad)


def test_execute_bad_perturb_exits_2_in_one_line():
    res = CliRunner().invoke(main_app, ["execute", str(PIVOT_DEMO), str(PIVOT_SCENE), "--perturb", "viscosity=2"])
    assert res.exit_code == 2 and "--perturb" in res.output and "Traceback" not in res.output


def test_true_scene_moves_the_wall_and_keeps_a_start_against_it():
    scene = load_scene(PIVOT_SCENE)
    before = scene.wall_clearance(scene.initial_pose.X)
    true = Perturbation.parse("wall=0.02:3,size=0.004").true_scene(scene)
    assert true.wall.yaw_deg == pytest.approx(3.0)
    assert np.allclose(true.object.extents, scene.object.extents + 0.004)
    assert scene.object.extents[0] == pytest.approx(0.158)      # the belief is untouched
    # the object still rests, and against the true wall at the scene's clearance
    assert true.wall_clearance(true.initial_pose.X) == pytest.approx(before, abs=1e-9)
    z = geometry.transform_points(true.initial_pose.X, true.object.corners_O)[:, 2]
    assert z.min() == pytest.approx(0.0, abs=1e-9)
    # the wall moved 2 cm away from the robot along its normal
    assert np.dot(true.wall.p_WF - scene.wall.p_WF, -scene.wall.normal_W) == pytest.approx(0.02)


def test_sim_world_has_the_scaled_frictions_and_mass():
    scene = load_scene(AVOID_SCENE)
    p = Perturbation.parse("friction_ground=0.6,friction_wall=1.2,friction_obstacles=0.8,friction_fingers=1.3,mass=1.5")
    with SimBackend(scene, perturb=p) as b:
        mu = lambda body, link=-1: pb.getDynamicsInfo(body, link, physicsClientId=b.client)[1]
        assert mu(b.ground) == pytest.approx(0.5 * 0.6)
        assert mu(b.fixtures[0]) == pytest.approx(0.5 * 1.2)             # the wall
        assert mu(b.fixtures[1]) == pytest.approx(0.5 * 0.8)             # obstacle1
        assert mu(b.robot, FINGER_LINKS[0]) == pytest.approx(1.0 * 1.3)
        assert pb.getDynamicsInfo(b.object, -1, physicsClientId=b.client)[0] == pytest.approx(0.4 * 1.5)


def test_dropped_frames_repeat_the_last_observation():
    scene = load_scene(AVOID_SCENE)
    with SimBackend(scene, seed=2, perturb=Perturbation.parse("drop=0.5,noise=0.005:2")) as b:
        seen = []
        for _ in range(120):
            b.step()
            seen.append(b.observe_object().translation.copy())
    new = sum(not np.array_equal(a, c) for a, c in zip(seen, seen[1:]))
    # 60 Hz ticks, 30 Hz frames: 60 frame times in 2 s, about half of them dropped
    assert 15 <= new <= 45, new


# ----------------------------------------------------------------------------------- contact
def _press(b, z: float, ticks: int = 120) -> None:
    X = pin.SE3(hand_down([1.0, 0.0, 0.0]), np.array([0.36, -0.06, z]))   # above obstacle1
    for _ in range(ticks):
        b.command_cartesian(X)
        b.step()


def test_hand_pressing_an_obstacle_is_a_named_collision():
    scene = load_scene(AVOID_SCENE)
    with SimBackend(scene, collision_force=20.0) as b:
        with pytest.raises(RobotCollision) as e:
            _press(b, 0.0)
        assert e.value.body == "obstacle1" and e.value.link.startswith("panda_") and e.value.force > 20
    with SimBackend(scene) as b:                       # recording only
        _press(b, 0.0)
        stats = b.contacts.summary()["robot_env"]
        assert any(s["b"] == "obstacle1" and s["peak_force"] > 20 and s["time"] > 0 for s in stats)
    with SimBackend(scene, collision_force=20.0) as b:  # free motion: no contact at all
        _press(b, 0.25, ticks=60)
        assert b.contacts.summary() == {"robot_env": [], "object_obstacle": []}


class _Instant:
    """A policy that ends at its first tick (the `policy.Policy` protocol without a coroutine)."""

    def __init__(self, success: bool = True):
        self.success, self.status = success, RUNNING

    def reset(self, task, obs) -> None:
        self.status = RUNNING

    def act(self, obs) -> Command:
        self.status = Status("succeeded") if self.success else Status("failed", "test")
        return Command()


def _instant(success: bool = True):
    return lambda **options: _Instant(success)


def test_collision_fails_the_trial_naming_link_and_body(monkeypatch):
    class IntoTheGround(CoroutinePolicy):
        def run(self, io, task):
            X = io.robot_state().X_WE
            for _ in range(240):
                io.command_cartesian(pin.SE3(X.rotation, X.translation - np.array([0, 0, 0.2])))
                yield
            return Outcome(True)
    monkeypatch.setitem(REGISTRY, "pivot", replace(REGISTRY["pivot"], policy=IntoTheGround))
    r = execute.run_trial(PIVOT_DEMO, PIVOT_SCENE)
    assert not r.success and r.failed_primitive == "pivot" and r.failure_reason.startswith("collision:")
    assert r.collision is not None and r.collision.peak_force > 20
    assert r.collision.b in ("ground", "wall") and r.collision.a in r.failure_reason
    assert any(c.a == r.collision.a for c in r.robot_env_contacts)


def test_move_robot_to_missing_a_waypoint_fails_with_its_reason(monkeypatch):
    def missing(*a, **k):           # a move_robot_to coroutine that ends at once, a waypoint missed
        return "contact not reached (9.0 mm off)"
        yield
    monkeypatch.setattr(execute, "move_robot_to", missing)
    r = execute.run_trial(PIVOT_DEMO, PIVOT_SCENE)
    assert not r.success and r.failed_primitive == "pivot"
    assert r.failure_reason == "move_robot_to: contact not reached (9.0 mm off)" and r.steps == []


def test_task_goal_failure_after_every_step_is_the_task_goals(monkeypatch):
    # the pivot "succeeds" at once, the object put where it was to end up (teleported: the test
    # plays the world); the grasp "succeeds" lifting nothing
    relocate = execute.relocate

    def teleport_then_relocate(ex, ik, step, X_obs, seed, home):
        if step.primitive == "grasp":
            ex.backend.set_object_pose(step.start.X)
            ex.drive(execute.hold(ex.io, 0.1))
            X_obs = execute.on_ground(ex.obs.object.X_WO, ik.scene)
        return relocate(ex, ik, step, X_obs, seed, home)
    monkeypatch.setattr(execute, "relocate", teleport_then_relocate)
    monkeypatch.setitem(REGISTRY, "pivot", replace(REGISTRY["pivot"], policy=_instant()))
    monkeypatch.setitem(REGISTRY, "grasp", replace(REGISTRY["grasp"], policy=_instant()))
    r = execute.run_trial(PIVOT_DEMO, PIVOT_SCENE)
    assert [s.success for s in r.steps] == [True, True]
    assert not r.success and r.failed_primitive == "task_goal" and "lifted" in r.failure_reason


# ----------------------------------------------------------------------------------- families
def test_family_draws_are_seeded_clear_and_applied():
    scene = load_scene(ROOT / "scenes" / "storage_test.yaml")
    fam = SceneFamily.model_validate({"wall_dx": 0.02, "wall_dyaw_deg": [-3, 3], "obstacle_dx": 0.01,
                                      "obstacle_dy": 0.01, "start_dx": 0.03, "start_dy": 0.03,
                                      "start_dyaw_deg": 12, "goal_with": "wall"})
    v = fam.draw(scene, np.random.default_rng([5, 3]))
    assert v == fam.draw(scene, np.random.default_rng([5, 3]))
    assert v != fam.draw(scene, np.random.default_rng([6, 3]))
    s = apply_variant(scene, v)
    assert start_clear(s)
    assert s.wall.x == pytest.approx(scene.wall.x + v["wall"][0])
    assert s.obstacles[0].xy[0] == pytest.approx(scene.obstacles[0].xy[0] + v["obstacles"][0][0])
    assert np.allclose(np.subtract(s.goal.max, scene.goal.max)[:2], s.wall.p_WF[:2] - scene.wall.p_WF[:2])
    assert load_scene.__module__  # the drawn scene is a valid scene file's model
    type(s).model_validate(s.model_dump(mode="json", by_alias=True))
    pivot = load_scene(PIVOT_SCENE)                     # a start against the wall stays there
    moved = apply_variant(pivot, {"wall": [0.03, 4.0], "start": [0.0, 0.02, 3.0]})
    assert moved.wall_clearance(moved.initial_pose.X) == pytest.approx(
        pivot.wall_clearance(pivot.initial_pose.X), abs=1e-6)


# ----------------------------------------------------------------------------------- suites
def fake_trial(demo, scene, *, object=None, seed=0, retarget_x=True, pose_noise=(0.0, 0.0),
               push="designed", variant=None, perturb=None, **_) -> TrialResult:
    """Fails more under model error; collides now and then; records what it was given."""
    rng = np.random.default_rng(seed)
    p = 0.9 - (0.3 if perturb else 0.0)
    ok = bool(rng.random() < p)
    hit = not ok and rng.random() < 0.5
    from extretarget.formats import ContactStat
    return TrialResult(scene=str(scene), demo=str(demo), object=object, seed=seed, push=push,
                       pose_noise=list(pose_noise), success=ok, variant=variant, perturb=perturb,
                       failed_primitive=None if ok else "push",
                       failure_reason=None if ok else ("collision: x" if hit else "push did not reach G_i"),
                       collision=ContactStat(a="panda_hand", b="wall", peak_force=30.0) if hit else None,
                       robot_env_contacts=[ContactStat(a="panda_hand", b="wall", peak_force=30.0 if hit else 5.0,
                                                       time=0.1)],
                       steps=[StepResult(primitive="push", success=ok, final_pos_err=0.01 + 0.01 * rng.random())])


SUITE = """\
name: transfer-test
seed: 3
trials: 2
splits: {tuning: [0, 50], held_out: [50, 100]}
families:
  fam: {wall_dx: 0.02, start_dx: 0.02, start_dy: 0.02, start_dyaw_deg: 10}
perturbations:
  real: {friction: [0.7, 1.3], mass: [0.7, 1.3], size: 0.005, noise: [0.005, 2], latency: [0.05, 0.05], wall_dx: 0.01, wall_dyaw_deg: 2}
cells:
  - {name: avoid, demo: DEMO, scene: SCENE, objects: ["class:short"], family: fam}
  - {name: avoid_real, demo: DEMO, scene: SCENE, objects: ["class:short"], family: fam, perturb: real, seeds: avoid}
sweeps:
  - {name: mass, cells: [avoid], levels: [{mass: [0.9, 1.1]}, {mass: [0.5, 1.5]}], labels: [small, big]}
tables:
  - {name: nominal, title: nominal, cells: [avoid]}
  - {name: realistic, title: realistic, cells: [avoid_real]}
"""


@pytest.fixture
def suite_path(tmp_path):
    path = tmp_path / "suite.yaml"
    path.write_text(SUITE.replace("DEMO", str(ROOT / "demos" / "avoidance.yaml"))
                    .replace("SCENE", str(AVOID_SCENE)))
    return path


def test_suite_draws_families_and_perturbations_per_trial_seed(suite_path):
    suite = load_suite(suite_path)
    assert suite.cell("avoid").objects == ["camera", "onion", "meat"]
    assert [c.name for c in suite.cells][-2:] == ["avoid.mass.1", "avoid.mass.2"]
    held, tuning = plan_trials(suite), plan_trials(suite, "tuning")
    assert {t.split for t in held.trials} == {"held_out"} and {t.index for t in held.trials} == {50, 51}
    assert not {t.seed for t in held.trials} & {t.seed for t in tuning.trials}
    by = {(t.cell, t.object, t.index): t for t in held.trials}
    a, r = by[("avoid", "camera", 50)], by[("avoid_real", "camera", 50)]
    assert a.seed == r.seed and a.variant == r.variant and a.perturb is None     # paired scenes
    assert 0.7 <= r.perturb["mass"] <= 1.3 and r.perturb["noise"] == [0.005, 2.0]
    assert len(set(r.perturb["friction"].values())) == 4                          # kinds drawn apart
    assert 0.5 <= by[("avoid.mass.2", "camera", 50)].perturb["mass"] <= 1.5
    assert plan_trials(load_suite(suite_path)).trials == held.trials              # deterministic
    assert len({t.key for t in held.trials}) == len(held.trials)


@pytest.mark.parametrize("edit, where", [
    (("tuning: [0, 50]", "tuning: [0, 60]"), "splits"),
    (("family: fam}", "family: nofam}"), "cells[0].family"),
    (("cells: [avoid], levels", "cells: [nope], levels"), "sweeps[0].cells[0]"),
    (("start_dx: 0.02", "start_dx: [0.02, 0.01]"), "families.fam.start_dx"),
])
def test_transfer_suite_errors_name_file_field_and_line(suite_path, edit, where):
    suite_path.write_text(suite_path.read_text().replace(*edit, 1))
    with pytest.raises(FormatError) as e:
        load_suite(suite_path)
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(str(suite_path)) and where in msg and ":" in msg, msg


def test_transfer_report_tables_curves_and_readme_section(suite_path, tmp_path):
    plan = plan_trials(load_suite(suite_path))
    out, other = tmp_path / "designed", tmp_path / "learned"
    run_suite(plan, out, workers=1, trial_fn=fake_trial, progress=False)
    run_suite(plan_trials(load_suite(suite_path).with_push("learned")), other, workers=1,
              trial_fn=fake_trial, progress=False)
    rec = collect(out).records[0]
    assert rec.split == "held_out" and rec.variant is not None
    report = show(out, beside=other)
    names = [t.name for t in report.tables]
    for name in ("contacts", "failures_nominal", "failures_realistic", "sweeps", "beside"):
        assert name in names
    info = json.loads((out / "eval_info.json").read_text())
    trials = collect(out).records
    cell_trials = [t for t in trials if t.task == "avoid"]
    assert info["contacts"]["avoid"]["collisions"] == sum(t.collision is not None for t in cell_trials)
    sweep = info["sweeps"]["by_cell"]["avoid"]["mass"]
    assert [e["cell"] for e in sweep] == ["avoid", "avoid.mass.1", "avoid.mass.2"]
    assert sweep[0]["n"] == 3                  # the base cell's trials on the sweep's seeds only
    assert (out / "sweep_avoid.png").stat().st_size > 0
    section = (out / "readme_section.md").read_text()
    for spec in load_suite(suite_path).tables:    # one line a condition table, its cells pooled
        k = sum(info["cells"][c]["sim"]["k"] for c in spec.cells)
        n = sum(info["cells"][c]["sim"]["n"] for c in spec.cells)
        hits = sum(info["contacts"][c]["collisions"] for c in spec.cells)
        assert f"- {spec.title}: {k}/{n} = " in section and f"; {hits} collisions > 20 N" in section
    assert "designed push beside learned push" in section


def test_rerun_finds_a_record_and_runs_its_drawn_scene(suite_path, tmp_path, monkeypatch):
    from extretarget.report import rerun as rr
    plan = plan_trials(load_suite(suite_path))
    spec = next(t for t in plan.trials if t.cell == "avoid_real")
    scene = apply_variant(load_scene(spec.scene).with_object(spec.object), spec.variant)
    record = fake_trial(spec.demo, spec.scene, object=spec.object, seed=spec.seed,
                        variant=spec.variant, perturb=spec.perturb).model_copy(
        update={"key": spec.key, "scene_drawn": scene.model_dump(mode="json", by_alias=True)})
    out = tmp_path / "o"
    out.mkdir()
    (out / "trials.jsonl").write_text(record.model_dump_json() + "\n")
    assert rr.find_record(out, spec.key[:10])["seed"] == spec.seed
    with pytest.raises(ValueError, match="no trial"):
        rr.find_record(out, "zzz")
    calls = []
    monkeypatch.setattr(execute, "run_trial", lambda *a, **k: calls.append((a, k)) or record)
    rr.rerun(record.model_dump(mode="json"))
    (_, scene_path), kw = calls[0]
    assert kw["variant"] == spec.variant and kw["perturb"] == spec.perturb and kw["seed"] == spec.seed
    edited = record.model_copy(update={"variant": {**spec.variant, "start": [0.05, 0.0, 0.0]}})
    with pytest.raises(ValueError, match="changed"):
        rr.rerun(edited.model_dump(mode="json"))


def test_fewer_trials_are_the_first_trials_of_the_suite(suite_path):
    suite = load_suite(suite_path)
    full, first = plan_trials(suite), plan_trials(suite.with_trials(1))
    assert {t.key for t in first.trials} < {t.key for t in full.trials}
    assert {t.index for t in first.trials} == {50}
