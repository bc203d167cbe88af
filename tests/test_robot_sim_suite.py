"""`report run --backend robot-sim` and scenes/suites/robot_sim_heldout.yaml, without a robot-sim
subprocess: the suite resolves to the generalization suite's draws, and the robot-sim trial function
hands the cell the scene the sim backend would run, judges on the cell's truth, records crashes
and resumes. The real cell: `tests/bench_robot_sim.py` (benchmark). A few seconds."""

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from extretarget import robot_sim
from extretarget.formats import Scene, TrialResult, load_scene
from extretarget.report.cli import app
from extretarget.report.runner import run_suite
from extretarget.report.suite import load_suite, plan_trials

ROOT = Path(__file__).resolve().parents[1]
SUITE = ROOT / "scenes" / "suites" / "robot_sim_heldout.yaml"
TASKS = ["avoidance", "storage", "grasping_pivot", "grasping", "retrieval"]
OBJECTS = ["cracker", "cereal", "cocoa", "flapjack", "oat", "seasoning", "wafer"]


def test_heldout_suite_is_the_generalization_suites_draws_for_table1():
    suite = load_suite(SUITE)
    held, tuning = plan_trials(suite, backend="robot-sim"), plan_trials(suite, "tuning", backend="robot-sim")
    for plan, indices in ((held, {9000, 9001}), (tuning, {0, 1})):
        assert len(plan.trials) == 70
        assert [c.name for c in suite.cells] == TASKS
        assert {(t.cell, t.object) for t in plan.trials} == {(c, o) for c in TASKS for o in OBJECTS}
        assert {t.index for t in plan.trials} == indices
        assert all(t.perturb is None and t.variant for t in plan.trials)   # nominal, drawn scenes
        assert len({json.dumps(t.variant, sort_keys=True) for t in plan.trials}) == 70
    assert not {t.seed for t in held.trials} & {t.seed for t in tuning.trials}
    # the generalization suite's nominal cells draw the same scenes from the same seeds
    general = load_suite(ROOT / "scenes" / "suites" / "generalization.yaml")
    assert all(suite.families[c] == general.families[c] for c in TASKS)
    theirs = {(t.cell, t.object, t.index): t for t in plan_trials(general).trials}
    for t in held.trials:
        g = theirs[t.cell, t.object, t.index]
        assert (t.seed, t.variant) == (g.seed, g.variant)
        assert t.key != g.key                    # another engine: another trial


def test_validate_accepts_the_suite():
    from extretarget.cli import app as main_app

    res = CliRunner().invoke(main_app, ["validate", str(SUITE)])
    assert res.exit_code == 0, res.output


class FakeCell:
    """RobotSimProcess without the subprocess: the scene file it was given, a truth it reports."""

    truth_success = True
    started: list = []

    def __init__(self, scene, workdir, **kw):
        self.scene, self.kw = Path(scene), kw
        self.config_path = Path(workdir) / "robot.yaml"
        self.truth = None

    def __enter__(self):
        FakeCell.started.append(self)
        return self

    def __exit__(self, *exc):
        self.truth = {"success": self.truth_success, "reason": None if self.truth_success else
                      "task goal: object centre [0.1, 0.2, 0.03] outside the region"}


@pytest.fixture
def fake_cell(monkeypatch):
    """The cell faked; the robot trial succeeding on its observed pose, on the scene file given."""
    FakeCell.started, FakeCell.truth_success = [], True
    monkeypatch.setattr(robot_sim, "RobotSimProcess", FakeCell)

    def robot_trial(demo, scene, config, *, object=None, seed=0, plan=None, **kw):
        s = load_scene(scene)
        return TrialResult(scene=str(scene), demo=str(demo), object=s.object.name, backend="franka",
                           seed=seed, success=True, judged_on="observed", sim_time=12.0)
    monkeypatch.setattr("extretarget.robot_trial.run_robot_trial", robot_trial)
    return FakeCell


def _tuning_trial(cell="storage", obj="cocoa"):
    return next(t for t in plan_trials(load_suite(SUITE), "tuning", backend="robot-sim").trials
                if (t.cell, t.object) == (cell, obj))


def test_the_cell_runs_the_scene_the_sim_backend_would_draw(fake_cell, monkeypatch, tmp_path):
    from extretarget import execute
    from extretarget.retarget.plan import Infeasible

    spec = _tuning_trial()
    kw = dict(object=spec.object, seed=spec.seed, variant=spec.variant, pose_noise=(0.005, 2.0))
    rec = robot_sim.suite_trial(Path(spec.demo), Path(spec.scene), workdir=tmp_path / "w", **kw)
    (cell,) = fake_cell.started
    assert cell.scene == tmp_path / "w" / "scene.yaml" and cell.kw["seed"] == spec.seed
    assert cell.kw["pose_noise"] == (0.005, 2.0)

    # the sim backend's record of the same trial (stopped at planning: no physics)
    class NoPlan:
        def __init__(self, scene):
            pass

        def plan(self, *a, **k):
            raise Infeasible(1, "push", "stop here", 0.0)
    monkeypatch.setattr("extretarget.retarget.plan.Retargeter", NoPlan)
    sim = execute.run_trial(Path(spec.demo), Path(spec.scene), **kw)
    assert sim.scene_drawn is not None and rec.scene_drawn == sim.scene_drawn
    assert load_scene(cell.scene) == Scene.model_validate(sim.scene_drawn)
    original = load_scene(spec.scene).with_object(spec.object)
    assert load_scene(cell.scene) != original                  # a drawn scene, not the test scene
    # the record: the sim backend's fields, the truth and the verdict on it
    assert (rec.scene, rec.demo, rec.variant, rec.pose_noise) == (sim.scene, sim.demo, sim.variant, sim.pose_noise)
    assert (rec.backend, rec.judged_on, rec.success, rec.observed_success) == ("robot-sim", "true", True, True)
    assert rec.truth == {"success": True, "reason": None}


def test_success_is_the_truths(fake_cell, tmp_path):
    spec = _tuning_trial()
    fake_cell.truth_success = False
    rec = robot_sim.suite_trial(Path(spec.demo), Path(spec.scene), workdir=tmp_path, object=spec.object,
                                seed=spec.seed, variant=spec.variant)
    assert (rec.success, rec.observed_success, rec.failed_primitive) == (False, True, "task_goal")
    assert rec.failure_reason.startswith("task goal: object centre")
    observed_failure = TrialResult(scene="s", demo="d", object="o", success=False, failed_primitive="pivot",
                                   failure_reason="pivot: timed out")
    judged = robot_sim.judged_on_truth(observed_failure, None)        # no TRUTH.json
    assert (judged.success, judged.failed_primitive, judged.failure_reason) == (False, "pivot", "pivot: timed out")
    assert not robot_sim.judged_on_truth(observed_failure.model_copy(update={"success": True}), None).success


def test_a_crashed_cell_is_a_failed_trial_saying_why(monkeypatch, tmp_path):
    class Dead(FakeCell):
        def __enter__(self):
            raise RuntimeError("robot-sim did not start (robot-sim.log):\nTraceback ...")
    monkeypatch.setattr(robot_sim, "RobotSimProcess", Dead)
    spec = _tuning_trial()
    rec = robot_sim.suite_trial(Path(spec.demo), Path(spec.scene), workdir=tmp_path, object=spec.object,
                                seed=spec.seed, variant=spec.variant)
    assert not rec.success and rec.aborted and rec.truth is None
    assert rec.failure_reason == "crashed: RuntimeError: robot-sim did not start (robot-sim.log):"
    assert "RuntimeError" in (tmp_path / "error.txt").read_text()
    with pytest.raises(ValueError, match="perturb"):     # a world robot-sim cannot model: bad input
        robot_sim.suite_trial(Path(spec.demo), Path(spec.scene), workdir=tmp_path, object=spec.object,
                              perturb={"mass": [1.2]})


def test_report_run_on_robot_sim_records_each_trial_in_its_workdir_and_resumes(fake_cell, tmp_path):
    plan = plan_trials(load_suite(SUITE).with_trials(1), "tuning", backend="robot-sim")
    out = tmp_path / "out"
    s = run_suite(plan, out, workers=1, trial_fn="extretarget.robot_sim:suite_trial", only=["grasping"],
                  progress=False)
    assert (s.planned, s.ran, s.successes, s.errors) == (7, 7, 7, [])
    records = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    assert {r["object"] for r in records} == set(OBJECTS) and all(r["truth"]["success"] for r in records)
    assert {c.scene.parent for c in fake_cell.started} == {out.resolve() / "work" / f"grasping-{o}-0"
                                                           for o in OBJECTS}
    assert json.loads((out / "suite.json").read_text())["backend"] == "robot-sim"
    again = run_suite(plan, out, workers=1, trial_fn="extretarget.robot_sim:suite_trial", only=["grasping"],
                      progress=False)
    assert (again.already_done, again.ran, len(fake_cell.started)) == (7, 0, 7)
    with pytest.raises(Exception, match="backend 'robot-sim', not 'sim'"):   # one engine per directory
        run_suite(plan_trials(load_suite(SUITE).with_trials(1), "tuning"), out, workers=1,
                  trial_fn=lambda *a, **k: None, progress=False)


def test_cli_backend_errors_are_one_line_exit_2(tmp_path):
    for args, message in ((["--backend", "mujoco"], "--backend must be sim or robot-sim"),
                          (["--backend", "robot-sim", "--trial-fn", "x:y"], "not both")):
        res = CliRunner().invoke(app, ["run", str(SUITE), "--out", str(tmp_path / "o"), *args])
        assert res.exit_code == 2 and message in res.output, res.output


def test_docgen_has_a_heldout_line_only_with_records(fake_cell, tmp_path):
    from extretarget.docgen import robot_sim_markdown

    for d, f in (("robot_sim", "table1.jsonl"), ("generalization", "trials.jsonl")):
        (tmp_path / "docs" / "results" / d).mkdir(parents=True)
        shutil.copy(ROOT / "docs" / "results" / d / f, tmp_path / "docs" / "results" / d)
    assert "Scene families on robot-sim" not in robot_sim_markdown(tmp_path)   # no records yet
    plan = plan_trials(load_suite(SUITE).with_trials(1), "tuning", backend="robot-sim")
    fake_cell.truth_success = False
    run_suite(plan, tmp_path / "docs" / "results" / "robot_sim_heldout", workers=1,
              trial_fn="extretarget.robot_sim:suite_trial", only=["avoidance"], progress=False)
    line = robot_sim_markdown(tmp_path).split("\n")[1]
    # no generalization record has a tuning seed: nothing to pair with
    assert "tuning split" in line and line.endswith("Avoidance 0/7 (0/0), Storage 0/0 (0/0), Grasping, by the wall 0/0 "
                                                     "(0/0), Grasping 0/0 (0/0), Retrieval 0/0 (0/0)")
