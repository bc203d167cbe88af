"""Benchmark: a whole push-pivot-grasp plan (remap_x, retarget_x x 2, retarget_q x 2) over 20
perturbed initial poses, for the Panda and the FR3 (skipped by the default run).

    python -m pytest tests/bench_plan.py -m benchmark -s

The test scene (scenes/grasping_test.yaml: wall 77.5 cm, -8.5 deg) is built once; the object's
initial pose moves by up to ±10 cm and turns by up to ±30 deg. A second run also perturbs the wall
(x 0.65-0.85 m, yaw ±20 deg), building the retargeter per scene (its construction timed apart).
For reference, the authors' Drake/SNOPT implementation takes 113 ms median per plan on this kind
of machine and fails 4 of 20 (shared/reference/ik-speed-notes.md).
"""

import time

import numpy as np
import pinocchio as pin
import pytest

from conftest import DEMOS, SCENES, bench_record
from extretarget.formats import load_demo, load_scene
from extretarget.evaluate.retarget import perturb
from extretarget.retarget.plan import Infeasible, Retargeter

N = 20


def _initial_poses(scene, rng):
    X = scene.initial_pose.X
    for _ in range(N):
        R = pin.utils.rotate("z", np.radians(rng.uniform(-30, 30))) @ X.rotation
        yield pin.SE3(R, X.translation + np.r_[rng.uniform(-0.1, 0.1, 2), 0.0])


def _time_plans(cases, clock=time.perf_counter):
    times, ok = [], 0
    for retargeter, demo, x0 in cases:
        t0 = clock()
        try:
            retargeter.plan(demo, x0=x0)
            ok += 1
        except Infeasible:
            pass
        times.append((clock() - t0) * 1e3)
    return np.array(times), ok


REPEATS = 5     # passes over the 20 poses in one process: the spread of the median across passes


@pytest.mark.benchmark
@pytest.mark.parametrize("robot", ["panda", "fr3"])
def test_bench_push_pivot_grasp_plan(robot):
    if robot == "fr3":
        pytest.importorskip("franky_sim", reason="the FR3 description needs the [franka] extra")
    demo = load_demo(DEMOS / "grasping.yaml")
    scene = load_scene(SCENES / "grasping_test.yaml").with_robot_model(robot)
    retargeter = Retargeter(scene)
    retargeter.plan(demo)                                    # warm up: imports, first allocation
    rng = np.random.default_rng(0)
    cases = [(retargeter, demo, x0) for x0 in _initial_poses(scene, rng)]
    times, ok = _time_plans(cases)
    print(f"\n{robot}: push-pivot-grasp plan, {N} perturbed initial poses: median {np.median(times):.2f} ms, "
          f"p95 {np.percentile(times, 95):.2f} ms, max {times.max():.2f} ms, feasible {ok}/{N}")
    # CPU time (time.process_time: what a shared machine's other processes do not inflate)
    cpu = [_time_plans(cases, time.process_time)[0] for _ in range(REPEATS)]
    med, p95 = np.array([np.median(c) for c in cpu]), np.array([np.percentile(c, 95) for c in cpu])
    print(f"{robot}: CPU time over {REPEATS} passes of the {N} poses: median of the medians {np.median(med):.2f} ms "
          f"(range {med.min():.2f}-{med.max():.2f}), p95 {np.median(p95):.2f} ms "
          f"(range {p95.min():.2f}-{p95.max():.2f})")

    rng = np.random.default_rng(1)
    cases, build = [], []
    for _ in range(N):
        s = perturb(scene, rng)
        t0 = time.perf_counter()
        cases.append((Retargeter(s), demo, None))
        build.append((time.perf_counter() - t0) * 1e3)
    times2, ok2 = _time_plans(cases)
    print(f"{robot}: push-pivot-grasp plan, {N} perturbed walls and poses: median {np.median(times2):.2f} ms, "
          f"p95 {np.percentile(times2, 95):.2f} ms, feasible {ok2}/{N}; "
          f"retargeter construction median {np.median(build):.2f} ms")
    bench_record(f"plan_{robot}", {"plans": N, "feasible": ok, "cpu_median_ms": round(float(np.median(med)), 3),
                                   "cpu_p95_ms": round(float(np.median(p95)), 3), "passes": REPEATS,
                                   "perturbed_walls_feasible": ok2})
    assert ok == N
    # issue 19's acceptance (on an idle machine): median <= 4 ms, p95 <= 6 ms per plan
    assert np.median(med) <= 4.0 and np.median(p95) <= 6.0
