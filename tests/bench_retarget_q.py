"""Benchmark: retarget_q solve times over 20 perturbed scenes (skipped by the default run).

    python -m pytest tests/bench_retarget_q.py -m benchmark -s

Scenes: wall x 0.65-0.85 m, yaw -20..20 deg; object (cracker box) x 0.38-0.52, y -0.12..0.12,
yaw -30..30 deg. `antipodal` is solved at the pivot start (the box flat, its bottom edge flush on
the wall: the object's yaw snapped to the wall, its position projected onto it), `grasp` at the
pose after the pivot (stood up against the wall), `top` at the initial pose on the ground. Each
solve is timed after one untimed solve of the same scene (the first call per process pays for
imports and allocation). Prints medians, p95 and feasible counts.
"""

import time

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

from extretarget.retarget.robot_ik import RobotIK
from test_robot import make_scene
from test_robot_ik import wall_pose

N = 20


def perturbed_cases(seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(N):
        sc = make_scene(wall_x=rng.uniform(0.65, 0.85), wall_yaw_deg=rng.uniform(-20, 20))
        xy = np.array([rng.uniform(0.38, 0.52), rng.uniform(-0.12, 0.12)])
        yaw = np.deg2rad(rng.uniform(-30, 30))
        yield sc, xy, yaw


@pytest.mark.benchmark
def test_bench_retarget_q():
    times = {"antipodal": [], "grasp": [], "top": []}
    ok = {k: 0 for k in times}
    failures = []
    for sc, xy, yaw in perturbed_cases():
        ik = RobotIK(sc)
        poses = {"antipodal": wall_pose(sc, xy, yaw), "grasp": wall_pose(sc, xy, yaw, standing=True),
                 "top": pin.SE3(Rotation.from_euler("z", yaw).as_matrix(), np.r_[xy, 0.03])}
        for req, X in poses.items():
            ik.solve(req, X)
            t = time.perf_counter()
            r = ik.solve(req, X)
            times[req].append(1e3 * (time.perf_counter() - t))
            ok[req] += r.success
            if not r.success:
                failures.append(f"{req} wall x {sc.wall.x:.3f} yaw {sc.wall.yaw_deg:.1f}: "
                                f"{r.message} [{', '.join(r.attempts)}] {1e3 * (time.perf_counter() - t):.0f} ms")
    for req, ts in times.items():
        print(f"\n{req:10s} feasible {ok[req]}/{N}  median {np.median(ts):.2f} ms  "
              f"p95 {np.percentile(ts, 95):.2f} ms  max {np.max(ts):.1f} ms")
    for f in failures:
        print("  failed:", f)
    assert ok["antipodal"] == N and ok["top"] == N
    assert ok["grasp"] >= N - 1       # a box stood up against a wall beyond ~0.83 m is out of reach
    assert np.median(times["antipodal"]) < 10 and np.median(times["grasp"]) < 10
    assert max(max(ts) for ts in times.values()) < 200
