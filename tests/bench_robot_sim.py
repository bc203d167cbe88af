"""Benchmark: the primitives tuned in PyBullet on a second engine (robot-sim: franky-sim's MuJoCo,
through `--backend franka`): a sim-to-sim transfer test.

    python -m pytest tests/bench_robot_sim.py -m benchmark -s                  # both parts
    python -m pytest tests/bench_robot_sim.py -m benchmark -s -k pivot         # the pivot, both engines
    python -m pytest tests/bench_robot_sim.py -m benchmark -s -k table1        # Table I on robot-sim
    python -m pytest tests/bench_robot_sim.py -m benchmark -s -k suite         # one suite trial

Pivot: the pivot-grasp by the wall (demos/grasping_pivot.yaml on scenes/grasping_pivot_test.yaml,
cracker) on PyBullet's SimBackend and on robot-sim through FrankaBackend: the TCP setpoint tracking
error over the pivot primitive (commanded Cartesian setpoint vs the TCP one control period later;
the pivot presses 1 cm into the face by design, so this is not zero on either engine), the object's
final pose error against the pivot's goal G_i, and the two engines' final poses against each other.

Table I: 7 standard objects x 1 trial x the five Table I tasks, each on a fresh robot-sim and
judged on MuJoCo's true pose (TRUTH.json), beside the same trial on PyBullet (seed 0, the
scene's own start, no noise). robot-sim runs at the
robot's own clock, below real time (about 0.6-0.8x here); one trial takes minutes. Results are
appended to $ROBOT_SIM_BENCH_OUT/table1.jsonl (default bench_out/robot_sim/) as they finish, so a
partial run still counts; trials already there are not rerun.
"""

import dataclasses
import json
import math
import os
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
OUT = Path(os.environ.get("ROBOT_SIM_BENCH_OUT", ROOT / "bench_out" / "robot_sim"))
TABLE1 = [("avoidance", "avoidance_test"), ("storage", "storage_test"),
          ("grasping_pivot", "grasping_pivot_test"), ("grasping", "grasping_test"),
          ("retrieval", "retrieval_test")]
OBJECTS = ["cracker", "cereal", "cocoa", "flapjack", "oat", "seasoning", "wafer"]


def _paths(task: str, scene: str) -> tuple[Path, Path]:
    return ROOT / "demos" / f"{task}.yaml", ROOT / "scenes" / f"{scene}.yaml"


def robot_sim_trial(task: str, scene: str, obj: str, workdir: Path, seed: int = 0) -> dict:
    """One trial on FrankaBackend (the code behind `execute --backend franka`) against a fresh cell."""
    from extretarget.robot_sim import cell_trial

    demo, scene_path = _paths(task, scene)
    t0 = time.time()
    try:
        result, truth = cell_trial(demo, scene_path, workdir, object=obj, seed=seed)
        trial, error = json.loads(result.model_dump_json()), None
    except Exception as e:           # a crash is data too: recorded, the run goes on
        trial, truth, error = None, None, f"{type(e).__name__}: {e}"
    return {"task": task, "object": obj, "seed": seed, "truth": truth, "trial": trial, "error": error,
            "wall_time": time.time() - t0}


def pybullet_trial(task: str, scene: str, obj: str, seed: int = 0) -> dict:
    from extretarget.execute import run_trial

    demo, scene_path = _paths(task, scene)
    return json.loads(run_trial(demo, scene_path, object=obj, seed=seed).model_dump_json())


def _timing(truth: dict | None) -> str:
    """robot-sim's own record of the command stream: a loaded machine starves the 1 kHz loop, the
    simulated arm then runs on stale torques (a real FCI would stop with a communication reflex),
    so a trial with gaps is not a test of the primitives."""
    if not truth:
        return ""
    return f"stale torque ticks max {truth.get('max_stale_torque_ticks')}, command gaps {truth.get('command_gaps')}"


def _summary(trial: dict | None) -> str:
    if trial is None:
        return "no trial (crashed)"
    if trial["success"]:
        return "success"
    return f"{trial.get('failed_primitive')}: {trial.get('failure_reason')}"


@pytest.mark.benchmark
def test_table1_on_robot_sim():
    from rich.console import Console
    from rich.table import Table

    from extretarget.robot_sim import truth_success

    OUT.mkdir(parents=True, exist_ok=True)
    log = OUT / "table1.jsonl"
    done = {(r["task"], r["object"]) for r in map(json.loads, log.read_text().splitlines())} if log.exists() else set()
    console = Console()
    # Object-major, so a partial run has every task on the same objects. PyBullet's trial is
    # deterministic: computed once per (task, object), kept in pybullet.jsonl.
    pb_log = OUT / "pybullet.jsonl"
    pb = {(r["task"], r["object"]): r for r in map(json.loads, pb_log.read_text().splitlines())} \
        if pb_log.exists() else {}
    for obj in OBJECTS:
        for task, scene in TABLE1:
            if (task, obj) in done:
                continue
            t = time.time()
            row = robot_sim_trial(task, scene, obj, OUT / f"{task}-{obj}")
            if (task, obj) not in pb:
                pb[task, obj] = {"task": task, "object": obj, "result": pybullet_trial(task, scene, obj)}
                with pb_log.open("a") as f:
                    f.write(json.dumps(pb[task, obj]) + "\n")
            row["pybullet"] = pb[task, obj]["result"]
            with log.open("a") as f:
                f.write(json.dumps(row) + "\n")
            ok = truth_success(row["truth"])
            console.print(f"{task:15s} {obj:10s} robot-sim {'ok' if ok else 'FAIL'} "
                          f"({_summary(row['trial']) if row['trial'] else row['error']}; "
                          f"truth: {row['truth'] and row['truth']['reason']}) "
                          f"pybullet {_summary(row['pybullet'])}  [{time.time() - t:.0f} s wall; "
                          f"{_timing(row['truth'])}]", highlight=False)
    rows = [json.loads(line) for line in log.read_text().splitlines()]
    table = Table(title="Table I on robot-sim (MuJoCo) vs PyBullet, 1 trial per object, seed 0 "
                        "(loaded 2-core machine)")
    for col in ("task", "robot-sim (true pose)", "robot-sim (observed, trial JSON)", "PyBullet"):
        table.add_column(col)
    for task, _ in TABLE1:
        mine = [r for r in rows if r["task"] == task]
        n = len(mine)
        truth_ok = sum(truth_success(r["truth"]) for r in mine)
        trial_ok = sum(bool(r["trial"] and r["trial"]["success"]) for r in mine)
        pb_ok = sum(bool(r["pybullet"]["success"]) for r in mine)
        table.add_row(task, f"{truth_ok}/{n}", f"{trial_ok}/{n}", f"{pb_ok}/{n}")
    console.print(table)
    for r in rows:
        if not truth_success(r["truth"]):
            console.print(f"  {r['task']}/{r['object']}: {_summary(r['trial'])} | truth: "
                          f"{r['truth'] and r['truth']['reason']} | PyBullet: {_summary(r['pybullet'])} | "
                          f"{_timing(r['truth'])}", highlight=False)
    # what the table reports: every trial ran to its truth, its observed verdict (the trial JSON)
    # is MuJoCo's true one, and the transfer holds, every trial succeeding on both engines
    assert all(r["error"] is None and r["truth"] is not None for r in rows), "a robot-sim trial crashed"
    assert all(bool(r["trial"]["success"]) == bool(r["truth"]["success"]) for r in rows), \
        "an observed verdict differs from the true one"
    failed = [f"{r['task']}/{r['object']}" for r in rows if not (r["truth"]["success"] and r["pybullet"]["success"])]
    assert not failed, f"failed on robot-sim or PyBullet: {failed}"


@pytest.mark.benchmark
def test_a_suite_trial_on_robot_sim(tmp_path):
    """`report run --backend robot-sim` end to end on one trial of the held-out suite's tuning
    split (never its held-out seeds): a fresh cell on the trial's drawn scene, the record judged
    on the cell's truth."""
    from extretarget.report.runner import BACKENDS, read_records, run_suite
    from extretarget.report.suite import load_suite, plan_trials

    plan = plan_trials(load_suite(ROOT / "scenes" / "suites" / "robot_sim_heldout.yaml").with_trials(1),
                       "tuning", backend="robot-sim")
    plan = dataclasses.replace(plan, trials=[t for t in plan.trials if (t.cell, t.object) == ("avoidance", "cracker")])
    summary = run_suite(plan, tmp_path, workers=1, trial_fn=BACKENDS["robot-sim"].trial_fn, progress=False)
    (rec,) = read_records(tmp_path / "trials.jsonl")[0]
    print(f"robot-sim suite trial: {rec['success']} ({rec['failure_reason']}), truth {rec['truth']}, "
          f"{rec['wall_time']:.0f} s wall", flush=True)
    assert summary.ran == 1 and rec["truth"] is not None and rec["split"] == "tuning"
    assert rec["backend"] == "robot-sim" and rec["scene_drawn"] and rec["variant"] == plan.trials[0].variant
    assert rec["success"] == rec["truth"]["success"]


# ------------------------------------------------------------------------------------ the pivot
def _record_pivot(monkeypatch, backend_cls, rec: dict):
    """rec["track"]: (position mm, rotation deg) of setpoint minus the TCP one control period later,
    at every step of the pivot primitive; rec["X_end"]: the object pose judged at its end."""
    import pinocchio as pin

    from extretarget import execute, primitives

    pivot = primitives.REGISTRY["pivot"]
    rec.update(track=[], X_end=None)
    active = []

    def factory(**options):
        policy = pivot.policy(**options)
        reset = policy.reset

        def reset_and_watch(task, obs):
            active.append(True)
            reset(task, obs)
        policy.reset = reset_and_watch
        return policy

    judged_pose = execute.judged_pose

    def judged_after_the_pivot(ex):
        # the executor judges each step's object pose right after its policy ends
        X = judged_pose(ex)
        if active:
            active.clear()
            rec["X_end"] = X
        return X

    monkeypatch.setitem(primitives.REGISTRY, "pivot", dataclasses.replace(pivot, policy=factory))
    monkeypatch.setattr(execute, "judged_pose", judged_after_the_pivot)
    command, step = backend_cls.command_cartesian, backend_cls.step

    def command_cartesian(self, X_WE_target, *a, **kw):
        self._bench_target = X_WE_target.copy()
        return command(self, X_WE_target, *a, **kw)

    def stepped(self):
        target = getattr(self, "_bench_target", None) if active else None
        step(self)
        if target is not None:
            X = self.robot_state().X_WE
            rec["track"].append((1e3 * np.linalg.norm(X.translation - target.translation),
                                 math.degrees(np.linalg.norm(pin.log3(X.rotation.T @ target.rotation)))))

    monkeypatch.setattr(backend_cls, "command_cartesian", command_cartesian)
    monkeypatch.setattr(backend_cls, "step", stepped)


@pytest.mark.benchmark
@pytest.mark.parametrize("obj", ["cracker"])
def test_pivot_on_both_engines(monkeypatch, obj, tmp_path):
    from rich.console import Console
    from rich.table import Table

    from extretarget import geometry
    from extretarget.backends.franka import FrankaBackend
    from extretarget.backends.sim import SimBackend
    from extretarget.execute import run_trial
    from extretarget.robot_sim import cell_trial

    demo, scene = _paths("grasping_pivot", "grasping_pivot_test")
    runs = {}
    for engine in ("PyBullet", "robot-sim (MuJoCo)"):
        rec: dict = {}
        with monkeypatch.context() as m:
            _record_pivot(m, SimBackend if engine == "PyBullet" else FrankaBackend, rec)
            if engine == "PyBullet":
                result = run_trial(demo, scene, object=obj, seed=0)
            else:
                result, truth = cell_trial(demo, scene, tmp_path / "cell", object=obj, seed=0)
                rec["truth"] = truth
        rec["result"] = result
        runs[engine] = rec
        # a trial stopped before its first step (e.g. the pose watchdog on a loaded machine) has no
        # pivot to report: say so rather than fail in the table
        assert result.steps, f"{engine}: no step ran: {result.failure_reason}"
    table = Table(title=f"the pivot of pivot-grasp by the wall ({obj}, seed 0) on both engines "
                        "(loaded 2-core machine)")
    for col in ("engine", "ticks", "TCP tracking mm mean / p95 / max", "deg mean / max",
                "object vs G_i cm / deg", "pivot", "trial"):
        table.add_column(col)
    for engine, rec in runs.items():
        e = np.array(rec["track"])
        st = rec["result"].steps[0]
        table.add_row(engine, str(len(e)), f"{e[:, 0].mean():.1f} / {np.percentile(e[:, 0], 95):.1f} / {e[:, 0].max():.1f}",
                      f"{e[:, 1].mean():.2f} / {e[:, 1].max():.2f}",
                      f"{st.final_pos_err * 100:.2f} / {st.final_rot_err_deg:.1f}",
                      "ok" if st.success else st.failure_reason, "success" if rec["result"].success else
                      f"{rec['result'].failed_primitive}: {rec['result'].failure_reason}")
    console = Console()
    console.print(table)
    Xa, Xb = (runs[k]["X_end"] for k in runs)
    console.print(f"object after the pivot, MuJoCo (observed, noise-free stream) vs PyBullet (true): "
                  f"{np.linalg.norm(Xa.translation - Xb.translation) * 100:.2f} cm, "
                  f"{math.degrees(geometry.rotation_angle(Xa.rotation, Xb.rotation)):.1f} deg; "
                  f"robot-sim truth at the end: {runs['robot-sim (MuJoCo)']['truth']}", highlight=False)
    # what the table reports: the pivot and the trial succeed on both engines, and the engines
    # leave the object at the same pose (measured 0.04 cm / 0.1 deg apart)
    for engine, rec in runs.items():
        assert rec["result"].steps[0].success and rec["result"].success, engine
    assert np.linalg.norm(Xa.translation - Xb.translation) < 0.01
    assert math.degrees(geometry.rotation_angle(Xa.rotation, Xb.rotation)) < 2.0
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"pivot_{obj}.json").write_text(json.dumps({k: {
        "track_mm_deg": v["track"], "X_end": geometry.xyz_quat(v["X_end"])[0].tolist()
        + geometry.xyz_quat(v["X_end"])[1].tolist(), "result": json.loads(v["result"].model_dump_json())}
        for k, v in runs.items()}))
