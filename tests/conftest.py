"""Shared fixtures: paths of the shipped scenes and demos; where benchmarks write their figures."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "scenes"
DEMOS = ROOT / "demos"

#: Every shipped demo with the test scene it is retargeted onto (paper Tables I and II, and the
#: compositions of issue 28).
PAIRS = [
    ("avoidance", "avoidance_test"),
    ("storage", "storage_test"),
    ("grasping_pivot", "grasping_pivot_test"),
    ("grasping", "grasping_test"),
    ("retrieval", "retrieval_test"),
    ("grasping_short", "grasping_short_test"),
    ("grasping_oat", "grasping_retarget_test"),
    ("grasping_salt", "grasping_retarget_test"),
    ("grasping_coffee", "grasping_retarget_test"),
    ("grasping_chocolate", "grasping_retarget_test"),
    ("push_pivot", "push_pivot_test"),                      # compositions beyond Table I (issue 28)
    ("push_push_pivot_grasp", "push_push_pivot_grasp_test"),
]


@pytest.fixture
def root() -> Path:
    return ROOT


def synthetic_trace(n: int = 300, seed: int = 0, scene: str = "grasping_test"):
    """A `Trace` of `n` ticks at 60 Hz shaped like a push-pivot-grasp trial's (relocation, then
    the three steps), its values drawn from `seed`; the header as the executor writes it. For
    the trace, dataset and viewer tests, which need no physics."""
    import numpy as np

    from extretarget.formats import load_scene
    from extretarget.trace import Trace

    rng = np.random.default_rng(seed)
    scene_m = load_scene(SCENES / f"{scene}.yaml")
    prims = ["push", "pivot", "grasp"]
    goals = [{"primitive": p, "xyz": [0.5 + 0.02 * i, 0.0, 0.05], "quat_xyzw": [0.0, 0.0, 0.0, 1.0],
              "pos_tol": 0.02, "rot_tol_deg": 15.0} for i, p in enumerate(prims)]
    contacts = [{"object_env": ["ground"], "robot_object": "none"},
                {"object_env": ["ground", "wall"], "robot_object": "top"},
                {"object_env": [], "robot_object": "grasp"}]
    trace = Trace({"scene": scene_m.model_dump(mode="json", by_alias=True), "goals": goals,
                   "robot_model": "panda", "seed": seed, "demo": "grasping", "primitives": prims,
                   "contacts": contacts, "perturb": None, "pose_noise": [0.0, 0.0], "control_dt": 1 / 60})
    # the steps' boundaries: a relocation (step -1) before each step
    bounds = np.linspace(0, n, 2 * len(prims) + 1).astype(int)
    for k in range(n):
        phase = int(np.searchsorted(bounds, k, side="right")) - 1
        step = phase // 2 if phase % 2 else -1
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        kind = ("joint", "cartesian", "hold")[k % 3]
        trace.record(
            t=k / 60.0, step=step, primitive=prims[step] if step >= 0 else "move_robot_to",
            q=rng.normal(size=7), dq=rng.normal(size=7), width=float(rng.uniform(0, 0.08)),
            tcp_xyz=rng.normal(size=3), tcp_quat_xyzw=quat,
            obj_xyz=np.array([0.5, 0.0, 0.05]) + 0.001 * k, obj_quat_xyzw=quat, obj_seen=bool(k % 7),
            obj_age=float(rng.uniform(0, 0.05)), true_obj_xyz=rng.normal(size=3), true_obj_quat_xyzw=quat,
            cmd_kind=kind, cmd_xyz=rng.normal(size=3), cmd_quat_xyzw=quat,
            cmd_q=rng.normal(size=7) if kind == "joint" else np.full(7, np.nan),
            cmd_width=0.08, cmd_force=70.0, f_object=float(rng.uniform(0, 5)), f_env=float("nan"))
    return trace


def bench_record(name: str, figures: dict) -> Path:
    """Write a benchmark's figures to $BENCH_OUT/NAME.json (default bench_out/) with the commit
    they were measured on, for docs/results/speed/ (copied there by hand, the docs generated)."""
    out = Path(os.environ.get("BENCH_OUT", ROOT / "bench_out"))
    out.mkdir(parents=True, exist_ok=True)
    git = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"], capture_output=True,
                         text=True)
    path = out / f"{name}.json"
    path.write_text(json.dumps({"code": git.stdout.strip() or None, **figures}, indent=1) + "\n")
    return path
