"""`extretarget report`: suites, the resumable runner, statistics and tables.

The trials here run a fast fake trial function (`fake_trial`, deterministic in its seed), so the
runner's behaviour is tested without physics. It is importable by spawned workers and subprocesses
because this directory is on their sys.path / PYTHONPATH.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import scipy.stats
from typer.testing import CliRunner

from extretarget.formats import FormatError, StepResult, TrialResult
from extretarget.formats.loader import read_yaml
from extretarget.report import paper, stats
from extretarget.report.cli import app
from extretarget.report.runner import append_line, execute_trial, read_records, run_suite
from extretarget.report.suite import derive_seed, load_suite, plan_trials, trial_key
from extretarget.report.tables import collect, failure_counts, show

TESTS = Path(__file__).resolve().parent
FAKE = "test_report:fake_trial"


def fake_trial(demo: Path, scene: Path, *, object: str | None = None, seed: int = 0,
               retarget_x: bool = True, pose_noise=(0.0, 0.0), push: str = "designed") -> TrialResult:
    """Succeeds with p = 0.8 (0.35 without retarget_x), else fails at a seeded primitive."""
    time.sleep(float(os.environ.get("FAKE_TRIAL_SLEEP", "0")))
    primitives = read_yaml(demo)[0]["primitives"]
    rng = np.random.default_rng(seed)
    success = bool(rng.random() < (0.8 if retarget_x else 0.35))
    fail_at = len(primitives) if success else int(rng.integers(len(primitives)))
    steps = [StepResult(primitive=p, success=i < fail_at, steps=100, sim_time=1.0)
             for i, p in enumerate(primitives[:fail_at + 1])]
    return TrialResult(scene=str(scene), demo=str(demo), object=object, retarget_x=retarget_x,
                       seed=seed, pose_noise=list(pose_noise), push=push, success=success,
                       failed_primitive=None if success else primitives[fail_at],
                       failure_reason=None if success else "goal not reached", steps=steps,
                       sim_time=float(len(steps)))


def crashing_trial(demo, scene, *, object=None, seed=0, **_) -> TrialResult:
    if object == "oat":
        raise RuntimeError("simulated bug")
    return fake_trial(demo, scene, object=object, seed=seed)


# ----------------------------------------------------------------------------------- fixtures
SCENE = """\
name: test-scene
object: cracker
initial_pose: {xyz: [0.45, 0.0, 0.03], rpy_deg: [0, 0, 0]}
"""
DEMO = """\
name: test-demo
scene: scene.yaml
primitives: [push, pivot, grasp]
switch_times: [1.0, 2.0]
trajectory:
  t: [0.0, 1.0, 2.0, 3.0]
  xyz: [[0.45, 0.0, 0.03], [0.6, 0.0, 0.03], [0.65, 0.0, 0.08], [0.65, 0.0, 0.15]]
  quat_xyzw: [[0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1]]
"""


def suite_text(trials: int = 2, seed: int = 0) -> str:
    return textwrap.dedent(f"""\
        name: test
        seed: {seed}
        trials: {trials}
        cells:
          - name: grasping
            label: Grasping
            demo: ../demo.yaml
            scene: ../scene.yaml
            objects: [cracker, oat, cocoa]
            paper: grasping
          - name: grasping_ablation
            demo: ../demo.yaml
            scene: ../scene.yaml
            objects: [cracker, oat, cocoa]
            retarget_x: false
            paper: grasping_ablation
          - name: short
            demo: ../demo.yaml
            scene: ../scene.yaml
            objects: [camera]
            trials: 3
            paper: grasping_short
        tables:
          - {{name: t1, title: Table one, cells: [grasping, grasping_ablation]}}
          - {{name: t2, title: Table two, cells: [short], rows: cells}}
        comparisons:
          - {{name: ablation, a: grasping, b: grasping_ablation}}
        """)


@pytest.fixture
def suite_file(tmp_path) -> Path:
    (tmp_path / "scene.yaml").write_text(SCENE)
    (tmp_path / "demo.yaml").write_text(DEMO)
    (tmp_path / "suites").mkdir()
    path = tmp_path / "suites" / "test.yaml"
    path.write_text(suite_text())
    return path


def records_of(out: Path) -> list[dict]:
    return read_records(out / "trials.jsonl")[0]


def comparable(recs: list[dict]) -> list[dict]:
    """Records without timing, sorted by key: what must match across runs."""
    return sorted(({k: v for k, v in r.items() if k != "wall_time"} for r in recs), key=lambda r: r["key"])


# ----------------------------------------------------------------------------------- statistics
def test_wilson_known_value():
    lo, hi = stats.wilson(4, 5)
    assert lo == pytest.approx(0.3755, abs=5e-4) and hi == pytest.approx(0.9638, abs=5e-4)
    # The score-interval formula, written out independently.
    z, p, n = scipy.stats.norm.ppf(0.975), 0.8, 5
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    assert (lo, hi) == pytest.approx((centre - half, centre + half), abs=1e-12)
    assert stats.wilson(0, 5)[0] == 0.0 and stats.wilson(5, 5)[1] == pytest.approx(1.0)
    assert all(math.isnan(x) for x in stats.wilson(0, 0))


def test_fisher_known_value():
    p = stats.fisher(31, 35, 13, 35)
    assert p == scipy.stats.fisher_exact([[31, 4], [13, 22]]).pvalue
    # Independent: two-sided p = sum of hypergeometric probabilities no larger than the observed one.
    total, succ, n1 = 70, 44, 35
    def prob(x):
        return math.comb(succ, x) * math.comb(total - succ, n1 - x) / math.comb(total, n1)
    observed = prob(31)
    p_sum = sum(prob(x) for x in range(max(0, n1 - (total - succ)), min(succ, n1) + 1)
                if prob(x) <= observed * (1 + 1e-7))
    assert p == pytest.approx(p_sum, rel=1e-9)
    assert p == pytest.approx(1.486e-5, rel=1e-3)


def test_paper_numbers_match_stated_overall_rates():
    for key, rate in paper.OVERALL.items():
        cell = paper.CELLS[key]
        assert round(cell.k / cell.n, 3) == rate, key
    assert {c.k for k, c in paper.CELLS.items() if k.startswith("retarget_")} == {5}


# ----------------------------------------------------------------------------------- suites
def test_paper_suite_plan():
    root = TESTS.parent / "scenes" / "suites"
    suite = load_suite(root / "paper.yaml", check_files=False)
    counts = {c.name: len(c.objects) * c.trials for c in suite.cells}
    assert sum(counts.values()) == 5 * 35 + 35 + 15 + 20
    assert suite.cell("grasping_ablation").retarget_x is False
    assert {c.paper for c in suite.cells} <= set(paper.CELLS)
    for c in suite.cells:  # every cell's hardware counterpart covers the same objects
        assert set(paper.CELLS[c.paper].successes) == set(c.objects), c.name
    assert load_suite(root / "smoke.yaml", check_files=False).name == "smoke"


def test_seeds_and_keys(suite_file):
    plan = plan_trials(load_suite(suite_file))
    assert len(plan.trials) == 2 * 3 + 2 * 3 + 3
    assert len({t.key for t in plan.trials}) == len(plan.trials)
    assert len({t.seed for t in plan.trials}) == len(plan.trials)
    t = plan.trials[0]
    assert t.seed == derive_seed(0, "grasping", "cracker", 0)
    # Stable across processes (sha256, not the salted hash()).
    code = ("from extretarget.report.suite import derive_seed, trial_key;"
            "print(derive_seed(0, 'grasping', 'cracker', 0), trial_key({'a': [1.5, 'x']}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONHASHSEED": "123"}).stdout.split()
    assert out == [str(t.seed), trial_key({"a": [1.5, "x"]})]
    # Same files, same keys; an edited demo makes new keys for its trials only.
    again = plan_trials(load_suite(suite_file))
    assert [x.key for x in again.trials] == [x.key for x in plan.trials]
    demo = suite_file.parent.parent / "demo.yaml"
    demo.write_text(DEMO.replace("name: test-demo", "name: test-demo-2"))
    edited = plan_trials(load_suite(suite_file))
    assert not {x.key for x in edited.trials} & {x.key for x in plan.trials}
    # The suite seed moves every seed; options are part of the key.
    suite_file.write_text(suite_text(seed=1))
    reseeded = plan_trials(load_suite(suite_file))
    assert reseeded.trials[0].seed != edited.trials[0].seed


def test_cells_sharing_seeds_are_paired(suite_file):
    """A cell that draws another's seeds gets that cell's seeds (hence placements) trial for trial,
    under keys of its own; the learned push suite pairs each learned cell with its designed one."""
    suite_file.write_text(suite_text().replace("retarget_x: false", "retarget_x: false\n    seeds: grasping"))
    plan = plan_trials(load_suite(suite_file))
    by = {(t.cell, t.object, t.index): t for t in plan.trials}
    for (cell, obj, i), t in by.items():
        if cell == "grasping_ablation":
            assert t.seed == by[("grasping", obj, i)].seed and t.key != by[("grasping", obj, i)].key
    shipped = plan_trials(load_suite(Path(__file__).resolve().parents[1] / "scenes/suites/learned_push.yaml",
                                     check_files=False))
    seeds = {(t.cell, t.object, t.index): t.seed for t in shipped.trials}
    learned = [k for k in seeds if k[0].endswith("_learned")]
    assert len(learned) == 4 * 7 * 5
    for cell, obj, i in learned:
        assert seeds[(cell, obj, i)] == seeds[(cell.replace("_learned", "_designed"), obj, i)]


@pytest.mark.parametrize("edit, where", [
    (("label: Grasping", "label: Grasping\n    demox: 1"), ":7: cells[0].demox: unknown key"),
    (("demo: ../demo.yaml", "demo: ../nope.yaml"), ":7: cells[0].demo: demo file not found"),
    (("objects: [cracker, oat, cocoa]", "objects: [cracker, oatt, cocoa]"),
     ":9: cells[0].objects[1]: unknown catalogue object 'oatt'"),
    (("trials: 3", "trials: 0"), ":21: cells[2].trials: Input should be greater than or equal to 1"),
    (("retarget_x: false", "retarget_x: maybe"), ":15: cells[1].retarget_x: Input should be a valid boolean"),
    (("paper: grasping_short", "paper: grasping_tall"), ":22: cells[2].paper: unknown paper cell"),
    (("cells: [short], rows: cells", "cells: [shortt]"), ":25: tables[1].cells[0]: unknown cell 'shortt'"),
    (("a: grasping,", "a: grasp,"), ":27: comparisons[0].a: unknown cell 'grasp'"),
    (("retarget_x: false", "retarget_x: false\n    seeds: grasp"), ":16: cells[1].seeds: unknown cell 'grasp'"),
    (("name: short", "name: grasping"), ":17: cells[2].name: duplicate cell name 'grasping'"),
    (("  - name: grasping_ablation\n", "  - name: grasping_ablation\n    pose_noise: [-0.01, 2]\n"),
     ":12: cells[1].pose_noise[0]: Input should be greater than or equal to 0"),
    (("paper: grasping\n", "paper: grasping\n    push: learned\n    push_policy: ../none.npz\n"),
     ":12: cells[0].push_policy: push_policy file not found"),
    (("paper: grasping\n", "paper: grasping\n    push_policy: ../demo.yaml\n"),
     ":11: cells[0].push_policy: push_policy needs push: learned"),
])
def test_suite_errors_are_one_line_with_location(suite_file, edit, where):
    suite_file.write_text(suite_text().replace(*edit, 1))
    with pytest.raises(FormatError) as e:
        load_suite(suite_file)
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(str(suite_file)) and where in msg, msg


def test_cli_bad_suite_exits_2(suite_file, tmp_path):
    suite_file.write_text(suite_text().replace("trials: 3", "trials: many"))
    res = CliRunner().invoke(app, ["run", str(suite_file), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2 and "cells[2].trials" in res.output and "Traceback" not in res.output
    res = CliRunner().invoke(app, ["show", str(tmp_path / "nowhere")])
    assert res.exit_code == 2 and "no trials.jsonl or trial .json files" in res.output


# ----------------------------------------------------------------------------------- runner
def test_pool_runs_resumes_and_matches_serial(suite_file, tmp_path):
    plan = plan_trials(load_suite(suite_file))
    serial = run_suite(plan, tmp_path / "serial", workers=1, trial_fn=FAKE, progress=False)
    assert serial.ran == len(plan.trials) and not serial.errors
    pool = run_suite(plan, tmp_path / "pool", workers=2, trial_fn=FAKE, progress=False)
    assert pool.ran == len(plan.trials)
    assert comparable(records_of(tmp_path / "pool")) == comparable(records_of(tmp_path / "serial"))
    again = run_suite(plan, tmp_path / "pool", workers=2, trial_fn=FAKE, progress=False)
    assert again.ran == 0 and again.already_done == len(plan.trials)
    recs = records_of(tmp_path / "pool")
    assert sorted(r["key"] for r in recs) == sorted(t.key for t in plan.trials)
    assert {r["task"] for r in recs} == {"grasping", "grasping_ablation", "short"}


def test_trial_errors_are_reported_not_recorded(suite_file, tmp_path):
    plan = plan_trials(load_suite(suite_file))
    out = tmp_path / "o"
    summary = run_suite(plan, out, workers=1, trial_fn=crashing_trial, progress=False)
    assert len(summary.errors) == 4 and summary.errors[0]["error"] == "RuntimeError: simulated bug"
    assert summary.ran == len(plan.trials) - 4
    assert all(r["object"] != "oat" for r in records_of(out))
    assert len(read_records(out / "errors.jsonl")[0]) == 4
    fixed = run_suite(plan, out, workers=1, trial_fn=FAKE, progress=False)  # retried on rerun
    assert fixed.ran == 4


def test_torn_last_line_is_ignored_and_rewritten(suite_file, tmp_path):
    plan = plan_trials(load_suite(suite_file))
    out = tmp_path / "o"
    run_suite(plan, out, workers=1, trial_fn=FAKE, progress=False, only=["grasping"])
    path = out / "trials.jsonl"
    good = path.read_bytes()
    lines = good.splitlines(keepends=True)
    path.write_bytes(b"".join(lines[:-1]) + lines[-1][: len(lines[-1]) // 2])  # killed mid-write
    recs, bad = read_records(path)
    assert len(recs) == len(lines) - 1 and bad == 0
    assert len(collect(out).records) == len(lines) - 1  # show tolerates it too
    summary = run_suite(plan, out, workers=1, trial_fn=FAKE, progress=False, only=["grasping"])
    assert summary.ran == 1
    assert comparable(read_records(path)[0]) == comparable(
        [json.loads(x) for x in good.splitlines()])
    assert path.read_bytes().endswith(b"\n") and all(json.loads(x) for x in path.read_bytes().splitlines())


def test_records_and_layout_hold_paths_relative_to_their_directory_and_rerun_after_a_move(suite_file, tmp_path):
    import shutil
    from extretarget.report.rerun import find_record
    plan = plan_trials(load_suite(suite_file))
    run_suite(plan, tmp_path / "out", workers=1, trial_fn=FAKE, progress=False, only=["grasping"])
    rec = records_of(tmp_path / "out")[0]
    assert (rec["scene"], rec["demo"]) == (os.path.join("..", "scene.yaml"), os.path.join("..", "demo.yaml"))
    cells = json.loads((tmp_path / "out" / "suite.json").read_text())["suite"]["cells"]
    assert {(c["scene"], c["demo"]) for c in cells} == {(rec["scene"], rec["demo"])}
    # the tree moved elsewhere (a clone): the record still names its files
    moved = tmp_path.parent / (tmp_path.name + "_moved")
    shutil.copytree(tmp_path, moved)
    found = find_record(moved / "out", rec["key"][:12])
    assert found["scene"] == str(moved / "scene.yaml") and found["demo"] == str(moved / "demo.yaml")


def test_append_line_is_whole_lines(tmp_path):
    path = tmp_path / "x.jsonl"
    for i in range(3):
        append_line(path, {"i": i, "s": "a\nb"})
    assert [r["i"] for r in read_records(path)[0]] == [0, 1, 2]
    assert path.read_text().count("\n") == 3


def _cli(args: list[str], env: dict) -> subprocess.Popen:
    code = "from extretarget.report.cli import app; app()"
    return subprocess.Popen([sys.executable, "-c", code, *args], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _alive(pid: str) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False


def test_sigkill_mid_suite_loses_and_repeats_nothing(suite_file, tmp_path):
    suite_file.write_text(suite_text(trials=4))
    plan = plan_trials(load_suite(suite_file))
    out = tmp_path / "killed"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
           "FAKE_TRIAL_SLEEP": "0.1"}
    args = ["run", str(suite_file), "--workers", "2", "--out", str(out), "--trial-fn", FAKE,
            "--no-progress"]
    proc = _cli(args, env)
    deadline = time.time() + 60
    while time.time() < deadline and len(records_of(out)) < 6:
        time.sleep(0.02)
    workers = Path(f"/proc/{proc.pid}/task/{proc.pid}/children").read_text().split()
    assert len(workers) >= 2  # the pool's spawned processes (and its resource tracker)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    while time.time() < deadline and any(_alive(w) for w in workers):
        time.sleep(0.05)
    assert time.time() < deadline, "workers outlived the killed runner"
    done_before = records_of(out)
    assert 6 <= len(done_before) < len(plan.trials), "the kill must land mid-suite"
    proc = _cli(args, {**env, "FAKE_TRIAL_SLEEP": "0"})
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr
    assert f"{len(done_before)} already done, ran {len(plan.trials) - len(done_before)}" in stdout
    recs = records_of(out)
    keys = [r["key"] for r in recs]
    assert len(keys) == len(set(keys)) == len(plan.trials)          # none repeated
    assert set(keys) == {t.key for t in plan.trials}               # none lost
    assert comparable(recs[:len(done_before)]) == comparable(done_before)  # kept as written
    # Same final table as an uninterrupted run.
    clean = tmp_path / "clean"
    run_suite(plan, clean, workers=1, trial_fn=FAKE, progress=False)
    show(clean)
    assert (out / "results.md").read_text() == (clean / "results.md").read_text()
    assert (out / "results.csv").read_text() == (clean / "results.csv").read_text()


# ----------------------------------------------------------------------------------- tables
def _synthetic(suite_file: Path, out: Path, successes: dict[tuple[str, str], int],
               failed_at: str = "pivot") -> None:
    """trials.jsonl with exactly `successes[(cell, object)]` successes per cell and object."""
    plan = plan_trials(load_suite(suite_file))
    out.mkdir()
    (out / "suite.json").write_text(json.dumps(plan.layout()))
    for t in plan.trials:
        ok = t.index < successes[(t.cell, t.object)]
        steps = [StepResult(primitive="push", success=True)] + \
            ([StepResult(primitive="pivot", success=True), StepResult(primitive="grasp", success=True)]
             if ok else [StepResult(primitive=failed_at, success=False)])
        rec = TrialResult(scene=t.scene, demo=t.demo, object=t.object, task=t.cell, seed=t.seed,
                          retarget_x=t.retarget_x, success=ok, failed_primitive=None if ok else failed_at,
                          steps=steps, key=t.key, wall_time=0.5)
        append_line(out / "trials.jsonl", rec.model_dump(mode="json"))


def test_comparison_note_does_not_depend_on_record_order(suite_file, tmp_path):
    # Workers finish in any order: a tie between two primitives must read the same either way.
    suite_file.write_text(suite_text(trials=5).replace("trials: 3", "trials: 5"))
    wanted = {("grasping", "cracker"): 5, ("grasping", "oat"): 5, ("grasping", "cocoa"): 5,
              ("grasping_ablation", "cracker"): 3, ("grasping_ablation", "oat"): 3,
              ("grasping_ablation", "cocoa"): 3, ("short", "camera"): 5}
    forward, backward = tmp_path / "f", tmp_path / "b"
    _synthetic(suite_file, forward, wanted)
    lines = (forward / "trials.jsonl").read_text().splitlines()
    failed = [i for i, line in enumerate(lines) if not json.loads(line)["success"]]
    for i in failed[::2]:          # 6 failures: 3 at the pivot, 3 at the grasp
        rec = json.loads(lines[i])
        rec["failed_primitive"] = "grasp"
        lines[i] = json.dumps(rec)
    (forward / "trials.jsonl").write_text("\n".join(lines) + "\n")
    backward.mkdir()
    (backward / "suite.json").write_text((forward / "suite.json").read_text())
    (backward / "trials.jsonl").write_text("\n".join(reversed(lines)) + "\n")
    notes = [{t.name: t for t in show(d).tables}["ablation"].notes for d in (forward, backward)]
    assert notes[0] == notes[1]
    assert any(n.endswith("failed trials ended in grasp 3, pivot 3") for n in notes[0])


def test_tables_from_synthetic_results(suite_file, tmp_path):
    suite_file.write_text(suite_text(trials=5).replace("trials: 3", "trials: 5"))
    wanted = {("grasping", "cracker"): 5, ("grasping", "oat"): 4, ("grasping", "cocoa"): 4,
              ("grasping_ablation", "cracker"): 2, ("grasping_ablation", "oat"): 1,
              ("grasping_ablation", "cocoa"): 0, ("short", "camera"): 3}
    out = tmp_path / "o"
    _synthetic(suite_file, out, wanted)
    report = show(out)
    tables = {t.name: t for t in report.tables}
    t1 = tables["t1"]
    assert t1.columns == ["", "Grasping (push-pivot-grasp)", "grasping_ablation (push-pivot-grasp)"]
    assert t1.rows[0] == ["cracker", "5/5", "2/5"] and t1.rows[2] == ["cocoa", "4/5", "0/5"]
    lo, hi = stats.wilson(13, 15)
    assert t1.rows[3] == ["overall", f"13/15 = 86.7% [{100 * lo:.1f}, {100 * hi:.1f}]",
                          "3/15 = 20.0% [7.0, 45.2]"]
    # hardware numbers over the same objects: cracker 4/5, oat 3/5, cocoa 3/5 in the paper's Table I
    assert t1.rows[4] == ["hardware (paper)", "10/15 = 66.7%", "5/15 = 33.3%"]
    assert tables["t2"].rows[0] == ["short", "push-pivot-grasp", "3/5"]
    ab = tables["ablation"]
    p = scipy.stats.fisher_exact([[13, 2], [3, 12]]).pvalue
    assert ab.rows[-1][:3] == ["Fisher exact p", "", stats.pvalue_str(p)]
    assert ab.rows[-1][4] == stats.pvalue_str(scipy.stats.fisher_exact([[10, 5], [5, 10]]).pvalue)
    # where the failures ended: 2 (oat, cocoa) in grasping, 12 in the ablation, all at the pivot
    assert f"{ab.columns[1]}: failed trials ended in pivot 2" in ab.notes
    assert f"{ab.columns[2]}: failed trials ended in pivot 12" in ab.notes
    fail = tables["failures"]
    pivot = next(r for r in fail.rows if r[0] == "pivot")
    # standard objects fail 14 trials (at pivot) of 30; pivot ran in all 30: 16 successes + 14 failures.
    assert pivot[1:3] == ["14/30", "46.7%"] and pivot[3] == "9.6%"
    # the synthetic trials of an object differ only in success: no identical-replicate warning
    # except where all of them agree (e.g. grasping/cracker 5/5, same simulated time 0)
    assert "grasping/cracker" in report.info["replicates"]["which"]
    assert "grasping/oat" not in report.info["replicates"]["which"]
    assert any("ran identical trials" in n for n in tables["summary"].notes)
    info = json.loads((out / "eval_info.json").read_text())
    assert info["trials"] == {"planned": 35, "finished": 35, "missing": 0, "ignored": {}}
    assert info["comparisons"][0]["sim"]["fisher_p"] == pytest.approx(p)
    assert info["cells"]["grasping"]["sim"]["wilson95"] == pytest.approx([lo, hi], abs=1e-6)
    md = (out / "results.md").read_text()
    assert "## Table one" in md and "| overall | 13/15 = 86.7%" in md
    assert "cracker,grasping,5,5,5,1.0" in (out / "results.csv").read_text()
    png = (out / "results.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_tables_mark_missing_and_ignore_stale(suite_file, tmp_path):
    out = tmp_path / "o"
    plan = plan_trials(load_suite(suite_file))
    run_suite(plan, out, workers=1, trial_fn=FAKE, progress=False, only=["grasping"])
    append_line(out / "trials.jsonl", {"not": "a trial"})
    stale = records_of(out)[0] | {"key": "0" * 64}
    append_line(out / "trials.jsonl", stale)
    report = show(out)
    t1 = report.tables[0]
    assert t1.rows[0][2] == "0/0*" and any("fewer trials finished" in n for n in t1.notes)
    assert report.info["trials"]["ignored"] == {"invalid": 1, "stale": 1}
    assert report.info["trials"]["missing"] == len(plan.trials) - 6


def test_show_reads_a_directory_of_trial_files(tmp_path):
    def trial(obj, seed, success):
        return TrialResult(scene="s.yaml", demo="demos/grasping.yaml", object=obj, seed=seed,
                           success=success, failed_primitive=None if success else "pivot")
    for i, (obj, ok) in enumerate([("cracker", True), ("cracker", False), ("oat", True)]):
        (tmp_path / f"trial{i}.json").write_text(trial(obj, i, ok).model_dump_json())
    report = show(tmp_path)
    t = report.tables[0]
    assert t.columns == ["", "grasping"] and t.rows[:2] == [["cracker", "1/2"], ["oat", "1/1"]]
    assert show(tmp_path).info == report.info  # its own eval_info.json is not read back as a trial


def test_failure_counts_attribute_primitive():
    ok = TrialResult(scene="s", demo="d", object="cracker", success=True,
                     steps=[StepResult(primitive="push", success=True)])
    failed = TrialResult(scene="s", demo="d", object="cracker", success=False, failed_primitive="grasp",
                         steps=[StepResult(primitive="push", success=True),
                                StepResult(primitive="grasp", success=False)])
    unrecorded = TrialResult(scene="s", demo="d", object="cracker", success=False,
                             failed_primitive="pivot", steps=[])
    planning = TrialResult(scene="s", demo="d", object="cracker", success=False,
                           failure_reason="retarget_x infeasible")
    goal = TrialResult(scene="s", demo="d", object="cracker", success=False, failed_primitive="task_goal",
                       steps=[StepResult(primitive="push", success=True)])
    c = failure_counts([ok, failed, unrecorded, planning, goal])
    # the task goal is judged in the trials whose every step succeeded (ok, goal)
    assert c["attempts"] == {"push": 3, "grasp": 1, "pivot": 1, "task_goal": 2}
    assert c["failures"] == {"push": 0, "grasp": 1, "pivot": 1, "task_goal": 1}
    assert c["ended"] == {"grasp": 1, "pivot": 1, "task_goal": 1}
    assert c["unattributed"] == {"retarget_x infeasible": 1}


def test_start_jitter_and_noise_override_enter_trials_and_keys():
    suite = load_suite(TESTS.parent / "scenes" / "suites" / "paper.yaml")
    plan = plan_trials(suite)
    assert all(t.start_jitter == (0.02, 10.0) for t in plan.trials)
    noisy = plan_trials(suite.with_pose_noise([0.005, 2.0]))
    assert all(t.pose_noise == (0.005, 2.0) for t in noisy.trials)
    # other noise, other trials: nothing of the zero-noise run is taken for them
    assert not {t.key for t in plan.trials} & {t.key for t in noisy.trials}


def test_push_override_keeps_the_seeds_and_changes_the_keys():
    """`report run --push learned`: every cell pushes with the learned push, on the trial seeds of
    the suite's own run (a paired comparison), under other keys; an unknown controller is refused."""
    suite = load_suite(TESTS.parent / "scenes" / "suites" / "paper.yaml")
    plan = plan_trials(suite)
    learned = plan_trials(suite.with_push("learned"))
    assert all(t.push == "learned" for t in learned.trials)
    assert [(t.cell, t.object, t.seed) for t in learned.trials] == [(t.cell, t.object, t.seed) for t in plan.trials]
    assert not {t.key for t in plan.trials} & {t.key for t in learned.trials}
    with pytest.raises(ValueError, match="designed or learned"):
        suite.with_push("fast")


def test_start_jitter_places_the_object_per_seed():
    """A seeded start: different seeds, different placements; the same seed, the same one."""
    from extretarget.execute import run_trial
    demo, scene = TESTS.parent / "demos" / "grasping.yaml", TESTS.parent / "scenes" / "grasping_test.yaml"
    kw = dict(start_jitter=(0.02, 10.0), plan=None)
    a = run_trial(demo, scene, seed=1, **kw)
    b = run_trial(demo, scene, seed=1, **kw)
    c = run_trial(demo, scene, seed=2, **kw)
    assert a.start_jitter == [0.02, 10.0] and a.success and c.success
    assert a.sim_time == b.sim_time and a.sim_time != c.sim_time


def test_learned_push_trials_are_keyed_by_their_policy_file(suite_file, tmp_path):
    """A learned-push cell's trials depend on the policy's bytes: another policy file (or the shipped
    one retrained) is another trial, not a stale result; designed cells keep their keys."""
    import shutil

    root = TESTS.parent / "policies"
    shutil.copy(root / "push_fingertip.npz", suite_file.parent / "other.npz")
    text = suite_text().replace("paper: grasping\n", "paper: grasping\n    push: learned\n", 1)
    suite_file.write_text(text)
    shipped = plan_trials(load_suite(suite_file))
    suite_file.write_text(text.replace("push: learned\n", "push: learned\n    push_policy: other.npz\n", 1))
    other = plan_trials(load_suite(suite_file))
    learned = [(a, b) for a, b in zip(shipped.trials, other.trials) if a.cell == "grasping"]
    assert learned and all(a.key != b.key for a, b in learned)
    assert all(a.push_policy == str(root / "push.npz") and b.push_policy == str(suite_file.parent / "other.npz")
               for a, b in learned)
    assert all(a.key == b.key and a.push_policy is None
               for a, b in zip(shipped.trials, other.trials) if a.cell != "grasping")
    # The trial function is handed the policy.
    seen = {}

    def trial(demo, scene, **kw):
        seen.update(kw)
        return fake_trial(demo, scene, **{k: v for k, v in kw.items() if k != "push_policy"})

    execute_trial(trial, learned[0][1])
    assert seen["push"] == "learned" and seen["push_policy"] == suite_file.parent / "other.npz"
