"""Benchmark: a push-pivot-grasp trial in DIRECT mode — real-time factor and where the time goes.

    python -m pytest tests/bench_execute.py -m benchmark -s

Splits each trial's CPU time (time.process_time) into world building (SimBackend construction:
URDF and mesh loading), physics stepping (time inside PyBullet's stepSimulation), the low-level controllers (torque laws: dynamics, Jacobians, state reads
and torque commands), online retargeting (RobotIK solves), the primitives' own logic (the rest of
`run_plan`: setpoints at the control rate, perception, bookkeeping; this includes the backend's
per-tick work outside its control timer: tracker frames, the contact monitor, the workspace check,
and the designed push's own loop, most of it) and the rest (loading the files, the plan, the
result). Three seeds in one process; medians and spreads are printed.
The backend splits its ticks into physics and controllers on the wall clock (a CPU-time clock is
a system call, ~3 us a tick), so the split holds on an idle machine only: the benchmark refuses to
report when a trial's wall time exceeds its CPU time by more than 5% (another process had the core).
Acceptance (issue 19): >= 45x real time in CPU time on one core, controllers and primitive logic
together <= 35% of the physics stepping (issue 3: controllers alone <= 30%). The physics-only
factor (sim time / stepping time) is the limit PyBullet itself sets.

`test_library_calls` runs the same trials with every PyBullet (but stepSimulation), Pinocchio, coal
and LAPACK function call timed (methods of their objects, e.g. SE3 products, are not): what the
controllers and primitive logic spend inside those libraries' Python bindings, which no change of
ours can take out of a 60 Hz Python tick, against the physics.
"""

import time
from pathlib import Path

import numpy as np
import pytest

from conftest import bench_record

ROOT = Path(__file__).resolve().parents[1]


def _trial(seed: int):
    """The benchmark's push-pivot-grasp trial (grasping demo on its test scene)."""
    from extretarget import execute

    return execute.run_trial(ROOT / "demos" / "grasping.yaml", ROOT / "scenes" / "grasping_test.yaml", seed=seed)


def _count_backends(monkeypatch, spent: dict) -> None:
    """Add each closed SimBackend's physics and controller seconds into spent["physics"] and
    spent["control"]."""
    from extretarget.backends import sim

    close = sim.SimBackend.close

    def close_and_count(self):
        spent["physics"] += self.physics_seconds
        spent["control"] += self.control_seconds
        close(self)

    monkeypatch.setattr(sim.SimBackend, "close", close_and_count)


@pytest.mark.benchmark
def test_push_pivot_grasp_speed(monkeypatch):
    from extretarget import execute
    from extretarget.backends import sim
    from extretarget.retarget import robot_ik

    spent = {"ik": 0.0, "physics": 0.0, "setup": 0.0, "control": 0.0, "run_plan": 0.0}

    def timed(fn, key):
        def wrapper(*a, **kw):
            t = time.process_time()
            try:
                return fn(*a, **kw)
            finally:
                spent[key] += time.process_time() - t
        return wrapper

    monkeypatch.setattr(robot_ik.RobotIK, "solve", timed(robot_ik.RobotIK.solve, "ik"))
    monkeypatch.setattr(robot_ik.RobotIK, "approach", timed(robot_ik.RobotIK.approach, "ik"))
    monkeypatch.setattr(execute, "run_plan", timed(execute.run_plan, "run_plan"))
    monkeypatch.setattr(sim.SimBackend, "__init__", timed(sim.SimBackend.__init__, "setup"))
    _count_backends(monkeypatch, spent)
    rows = []
    for seed in range(3):
        for k in spent:
            spent[k] = 0.0
        cpu0, wall0 = time.process_time(), time.perf_counter()
        r = _trial(seed)
        cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0
        assert wall <= 1.05 * cpu, (f"seed {seed}: wall {wall:.2f} s against CPU {cpu:.2f} s: the machine "
                                    "is busy, and the wall-clock split would not be the CPU's")
        ph, ct, ik, su = spent["physics"], spent["control"], spent["ik"], spent["setup"]
        logic = spent["run_plan"] - ph - ct - ik
        rest = cpu - spent["run_plan"] - su
        rows.append(dict(ok=r.success, sim=r.sim_time, wall=r.wall_time, cpu=cpu, setup=su, physics=ph,
                         ik=ik, control=ct, logic=logic, rest=rest))
    print("\nseed ok    sim_s  cpu_s RTF_cpu setup_s physics_s control_s  ik_s logic_s rest_s "
          "(control+logic)/physics")
    for k, w in enumerate(rows):
        print(f"{k:4d} {w['ok']!s:5s} {w['sim']:6.1f} {w['cpu']:6.2f} {w['sim'] / w['cpu']:7.1f} "
              f"{w['setup']:7.2f} {w['physics']:9.2f} {w['control']:9.2f} {w['ik']:5.2f} {w['logic']:7.2f} "
              f"{w['rest']:6.2f} {(w['control'] + w['logic']) / w['physics']:8.2f}")

    def spread(key):
        v = np.array([w[key] for w in rows])
        return f"median {np.median(v):.2f} (min {v.min():.2f}, max {v.max():.2f})"

    rtf = np.array([w["sim"] / w["cpu"] for w in rows])
    limit = np.array([w["sim"] / w["physics"] for w in rows])
    share = np.array([(w["control"] + w["logic"]) / w["physics"] for w in rows])
    print(f"real-time factor (CPU, one core): median {np.median(rtf):.1f}x (min {rtf.min():.1f}, "
          f"max {rtf.max():.1f}); PyBullet stepping alone: median {np.median(limit):.1f}x "
          f"(min {limit.min():.1f}, max {limit.max():.1f})")
    alone = np.array([w["control"] / w["physics"] for w in rows])
    print(f"controllers / physics: median {np.median(alone):.2f} (min {alone.min():.2f}, max {alone.max():.2f})")
    print(f"(controllers + primitive logic) / physics: median {np.median(share):.2f} "
          f"(min {share.min():.2f}, max {share.max():.2f}); per trial s: physics {spread('physics')}, "
          f"controllers {spread('control')}, primitive logic {spread('logic')}, rest {spread('rest')}, "
          f"setup {spread('setup')}")
    bench_record("execute", {"trials": len(rows), "succeeded": sum(w["ok"] for w in rows),
                             "rtf_cpu_median": round(float(np.median(rtf)), 1),
                             "rtf_physics_only_median": round(float(np.median(limit)), 1),
                             "controllers_share_median": round(float(np.median(alone)), 3),
                             "controllers_logic_share_median": round(float(np.median(share)), 3)})
    assert all(w["ok"] for w in rows)
    sim_t = sum(w["sim"] for w in rows)
    physics = sum(w["physics"] for w in rows)
    control = sum(w["control"] for w in rows)
    logic = sum(w["logic"] for w in rows)
    assert control / physics <= 0.30                           # issue 3
    assert sim_t / sum(w["cpu"] for w in rows) >= 45.0          # issue 19 (issue 3: 20x)
    assert (control + logic) / physics <= 0.35                  # issue 19


@pytest.mark.benchmark
def test_library_calls(monkeypatch):
    import collections
    import types

    import coal
    import pinocchio as pin
    import pybullet as pb
    from scipy.linalg import lapack

    from extretarget import execute
    from extretarget.backends import sim
    from extretarget.retarget import robot_ik

    clock = time.perf_counter       # the clock SimBackend.step splits its ticks with
    spent: collections.Counter = collections.Counter()
    calls: collections.Counter = collections.Counter()
    state = {"on": False}           # inside run_plan and outside IK (which the share leaves out)

    def timed_call(name, fn):
        def wrapper(*a, **kw):
            if not state["on"]:
                return fn(*a, **kw)
            t = clock()
            try:
                return fn(*a, **kw)
            finally:
                spent[name] += clock() - t
                calls[name] += 1
        return wrapper

    for module, prefix in ((pb, "pybullet"), (pin, "pinocchio"), (coal, "coal")):
        for name in dir(module):
            fn = getattr(module, name)
            if name.startswith("_") or name == "stepSimulation" or isinstance(fn, type) or not callable(fn) \
                    or isinstance(fn, types.ModuleType):
                continue
            monkeypatch.setattr(module, name, timed_call(f"{prefix}.{name}", fn))
    for name in ("dposv", "dgeev"):
        monkeypatch.setattr(lapack, name, timed_call(f"lapack.{name}", getattr(lapack, name)))

    def switched(fn, on):
        def wrapper(*a, **kw):
            before, state["on"] = state["on"], on
            try:
                return fn(*a, **kw)
            finally:
                state["on"] = before
        return wrapper

    monkeypatch.setattr(execute, "run_plan", switched(execute.run_plan, True))
    monkeypatch.setattr(robot_ik.RobotIK, "solve", switched(robot_ik.RobotIK.solve, False))
    monkeypatch.setattr(robot_ik.RobotIK, "approach", switched(robot_ik.RobotIK.approach, False))
    backends = {"physics": 0.0, "control": 0.0}
    _count_backends(monkeypatch, backends)
    ticks = 0
    for seed in range(3):
        r = _trial(seed)
        assert r.success
        ticks += round(r.sim_time * sim.Physics().control_hz)
    physics = backends["physics"]
    total = sum(spent.values())
    print(f"\n3 trials, {ticks} control ticks, physics {physics:.2f} s: PyBullet, Pinocchio, coal and LAPACK calls "
          f"in the controllers and primitive logic: {total / physics:.3f} of physics "
          f"({1e6 * total / ticks:.1f} us a tick, {sum(calls.values()) / ticks:.1f} calls a tick)")
    for name, t in spent.most_common(12):
        print(f"  {name:42s} {t / physics:.3f} of physics  {calls[name] / ticks:5.2f} calls a tick "
              f"{1e6 * t / calls[name]:6.2f} us a call")
    # every tick reads the joint states, commands the arm and reads the object's pose and contacts
    assert all(calls[f"pybullet.{n}"] >= ticks for n in
               ("getJointStates", "setJointMotorControlArray", "getBasePositionAndOrientation", "getContactPoints"))
