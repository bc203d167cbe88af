"""Benchmark: the primitives tuned in PyBullet on a second engine (robot-sim: franky-sim's MuJoCo,
through `--backend franka`): a sim-to-sim transfer test.

    python -m pytest tests/bench_robot_sim.py -m benchmark -s                  # both parts
    python -m pytest tests/bench_robot_sim.py -m benchmark -s -k pivot         # the pivot, both engines
    python -m pytest tests/bench_robot_sim.py -m benchmark -s -k table1        # Table I on robot-sim

Pivot: the pivot-grasp by the wall (demos/grasping_pivot.yaml on scenes/grasping_pivot_test.yaml,
cracker) on PyBullet's SimBackend and on robot-sim through FrankaBackend: the TCP setpoint tracking
error over the pivot primitive (commanded Cartesian setpoint vs the TCP one control period later;
the pivot presses 1 cm into the face by design, so this is not zero on either engine), the object's
final pose error against the pivot's goal G_i, and the two engines' final poses against each other.

Table I: 7 standard objects x 1 trial x the five Table I tasks, each on a fresh robot-sim and
judged on MuJoCo's true pose (TRUTH.json), beside the same trial on PyBullet. robot-sim runs at the
robot's own clock, below real time (about 0.6-0.8x here); one trial takes minutes. Results are
appended to $ROBOT_SIM_BENCH_OUT/table1.jsonl (default bench_out/robot_sim/) as they finish, so a
partial run still counts; trials already there are not rerun.
"""

import dataclasses
import json
import math
import os
import subprocess
import sys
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
TRIAL_TIMEOUT = 1200.0           # s of wall time per robot-sim trial


def _paths(task: str, scene: str) -> tuple[Path, Path]:
    return ROOT / "demos" / f"{task}.yaml", ROOT / "scenes" / f"{scene}.yaml"


def _goal_plan(demo: Path, scene: Path, obj: str, seed: int, workdir: Path) -> Path | None:
    """The plan robot-sim judges a goal-less scene by (the plan execute builds: same inputs, seed)."""
    from extretarget.formats import dump_yaml, load_demo, load_scene, to_yaml_dict
    from extretarget.retarget.plan import build_plan

    scene_m = load_scene(scene).with_object(obj)
    if scene_m.goal is not None:
        return None
    path = workdir / "plan.yaml"
    dump_yaml(to_yaml_dict(build_plan(load_demo(demo), scene_m, seed=seed)), path)
    return path


def robot_sim_trial(task: str, scene: str, obj: str, workdir: Path, seed: int = 0) -> dict:
    """One trial as a user runs it: robot-sim in one process, `execute --backend franka` in another."""
    from extretarget.robot_sim import RobotSimProcess

    demo, scene_path = _paths(task, scene)
    workdir.mkdir(parents=True, exist_ok=True)
    plan = _goal_plan(demo, scene_path, obj, seed, workdir)
    t0 = time.time()
    with RobotSimProcess(scene_path, workdir, object=obj, plan=plan, seed=seed) as cell:
        r = subprocess.run([sys.executable, "-m", "extretarget", "execute", str(demo), str(scene_path),
                            "--backend", "franka", "--robot", str(cell.config_path), "--object", obj,
                            "--seed", str(seed), "-o", str(workdir / "trial.json")],
                           capture_output=True, text=True, timeout=TRIAL_TIMEOUT)
        (workdir / "execute.log").write_text(r.stdout + r.stderr)
    truth = cell.truth
    trial = json.loads((workdir / "trial.json").read_text()) if (workdir / "trial.json").exists() else None
    return {"task": task, "object": obj, "seed": seed, "exit": r.returncode, "truth": truth,
            "trial": trial, "wall_time": time.time() - t0,
            "stderr_tail": None if trial is not None else (r.stdout + r.stderr)[-2000:]}


def pybullet_trial(task: str, scene: str, obj: str, seed: int = 0) -> dict:
    from extretarget.execute import run_trial

    demo, scene_path = _paths(task, scene)
    return json.loads(run_trial(demo, scene_path, object=obj, seed=seed).model_dump_json())


def _summary(trial: dict | None) -> str:
    if trial is None:
        return "no trial JSON"
    if trial["success"]:
        return "success"
    return f"{trial.get('failed_primitive')}: {trial.get('failure_reason')}"


@pytest.mark.benchmark
def test_table1_on_robot_sim():
    from rich.console import Console
    from rich.table import Table

    OUT.mkdir(parents=True, exist_ok=True)
    log = OUT / "table1.jsonl"
    done = {(r["task"], r["object"]) for r in map(json.loads, log.read_text().splitlines())} if log.exists() else set()
    console = Console()
    for task, scene in TABLE1:
        for obj in OBJECTS:
            if (task, obj) in done:
                continue
            t = time.time()
            row = robot_sim_trial(task, scene, obj, OUT / f"{task}-{obj}")
            row["pybullet"] = pybullet_trial(task, scene, obj)
            with log.open("a") as f:
                f.write(json.dumps(row) + "\n")
            ok = row["truth"] is not None and row["truth"]["success"]
            console.print(f"{task:15s} {obj:10s} robot-sim {'ok' if ok else 'FAIL'} "
                          f"({_summary(row['trial'])}; truth: {row['truth'] and row['truth']['reason']}) "
                          f"pybullet {_summary(row['pybullet'])}  [{time.time() - t:.0f} s wall]", highlight=False)
    rows = [json.loads(line) for line in log.read_text().splitlines()]
    table = Table(title="Table I on robot-sim (MuJoCo) vs PyBullet, 1 trial per object, seed 0 "
                        "(loaded 2-core machine)")
    for col in ("task", "robot-sim (true pose)", "robot-sim (observed, trial JSON)", "PyBullet"):
        table.add_column(col)
    for task, _ in TABLE1:
        mine = [r for r in rows if r["task"] == task]
        n = len(mine)
        truth_ok = sum(bool(r["truth"] and r["truth"]["success"]) for r in mine)
        trial_ok = sum(bool(r["trial"] and r["trial"]["success"]) for r in mine)
        pb_ok = sum(bool(r["pybullet"]["success"]) for r in mine)
        table.add_row(task, f"{truth_ok}/{n}", f"{trial_ok}/{n}", f"{pb_ok}/{n}")
    console.print(table)
    for r in rows:
        if not (r["truth"] and r["truth"]["success"]):
            console.print(f"  {r['task']}/{r['object']}: {_summary(r['trial'])} | truth: "
                          f"{r['truth'] and r['truth']['reason']} | PyBullet: {_summary(r['pybullet'])}",
                          highlight=False)


# ------------------------------------------------------------------------------------ the pivot
def _record_pivot(monkeypatch, backend_cls, log: list):
    """Log (setpoint, TCP one period later) at every control step of the pivot primitive."""
    from extretarget import primitives

    pivot = primitives.REGISTRY["pivot"]
    active = []

    def factory(*a, **kw):
        inner = pivot.controller(*a, **kw)

        def controller(backend, task):
            active.append(True)
            try:
                return inner(backend, task)
            finally:
                active.clear()
        return controller

    monkeypatch.setitem(primitives.REGISTRY, "pivot", dataclasses.replace(pivot, controller=factory))
    command, step = backend_cls.command_cartesian, backend_cls.step

    def command_cartesian(self, X_WE_target, *a, **kw):
        self._bench_target = X_WE_target.copy()
        return command(self, X_WE_target, *a, **kw)

    def stepped(self):
        target = getattr(self, "_bench_target", None) if active else None
        step(self)
        if target is not None:
            X = self.robot_state().X_WE
            log.append((np.linalg.norm(X.translation - target.translation),
                        math.degrees(np.linalg.norm(pin_log3(X.rotation.T @ target.rotation)))))

    monkeypatch.setattr(backend_cls, "command_cartesian", command_cartesian)
    monkeypatch.setattr(backend_cls, "step", stepped)


def pin_log3(R):
    import pinocchio as pin
    return pin.log3(R)
