"""Benchmark: a push-pivot-grasp trial in DIRECT mode — real-time factor and where the time goes.

    python -m pytest tests/bench_execute.py -m benchmark -s

Splits the trial's wall time into world building (SimBackend construction: URDF and mesh loading),
physics stepping (time inside PyBullet's stepSimulation), the low-level controllers (torque laws:
dynamics, Jacobians, state reads and torque commands), online retargeting (RobotIK solves: plan +
retarget_q per step) and the rest (primitive logic at the control rate, perception, bookkeeping).
Acceptance (issue 3): >= 20x real time for the whole trial and the controllers <= 30% of the
physics stepping time. The primitive logic is reported beside it. The breakdown is in CPU time
(time.process_time: robust to other processes on a shared machine); the real-time factor is sim
time over wall time.
"""

import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.benchmark
def test_push_pivot_grasp_speed(monkeypatch):
    from extretarget import execute
    from extretarget.backends import sim
    from extretarget.retarget import robot_ik

    spent = {"ik": 0.0, "physics": 0.0, "setup": 0.0, "control": 0.0}
    solve, approach = robot_ik.RobotIK.solve, robot_ik.RobotIK.approach

    def timed(fn):
        def wrapper(*a, **kw):
            t = time.process_time()
            try:
                return fn(*a, **kw)
            finally:
                spent["ik"] += time.process_time() - t
        return wrapper

    monkeypatch.setattr(robot_ik.RobotIK, "solve", timed(solve))
    monkeypatch.setattr(robot_ik.RobotIK, "approach", timed(approach))
    close = sim.SimBackend.close

    def close_and_count(self):
        spent["physics"] += self.physics_seconds
        spent["control"] += self.control_seconds
        close(self)

    monkeypatch.setattr(sim.SimBackend, "close", close_and_count)
    init = sim.SimBackend.__init__

    def timed_init(self, *a, **kw):
        t = time.process_time()
        init(self, *a, **kw)
        spent["setup"] += time.process_time() - t

    monkeypatch.setattr(sim.SimBackend, "__init__", timed_init)
    rows = []
    for seed in range(3):
        spent.update(ik=0.0, physics=0.0, setup=0.0, control=0.0)
        cpu0 = time.process_time()
        r = execute.run_trial(ROOT / "demos" / "grasping.yaml", ROOT / "scenes" / "grasping_test.yaml",
                              seed=seed)
        cpu = time.process_time() - cpu0
        control = spent["control"]
        logic = cpu - spent["physics"] - spent["ik"] - spent["setup"] - control
        rows.append((r.success, r.sim_time, r.wall_time, spent["physics"], spent["ik"], control,
                     spent["setup"], logic))
    print("\nseed ok    sim_s wall_s   RTF setup_s physics_s  ik_s control_s logic_s control/physics")
    for k, (ok, st, wt, ph, ik, ct, su, lg) in enumerate(rows):
        print(f"{k:4d} {ok!s:5s} {st:6.1f} {wt:6.2f} {st / wt:5.1f} {su:7.2f} {ph:9.2f} {ik:5.2f} "
              f"{ct:9.2f} {lg:7.2f} {ct / ph:8.2f}")
    assert all(r[0] for r in rows)
    sim_t = sum(r[1] for r in rows)
    cpu_t = sum(r[3] + r[4] + r[5] + r[6] + r[7] for r in rows)
    physics = sum(r[3] for r in rows)
    control = sum(r[5] for r in rows)
    print(f"real-time factor: {sim_t / sum(r[2] for r in rows):.1f}x wall, {sim_t / cpu_t:.1f}x CPU "
          f"(one core); controllers / physics {control / physics:.2f}")
    # On one core: CPU time (the wall clock also counts other processes on a shared machine).
    assert sim_t / cpu_t >= 20.0
    assert control / physics <= 0.30
