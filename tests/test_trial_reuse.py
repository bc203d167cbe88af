"""A trial's record does not depend on what ran before it in the same worker process.

A suite worker runs many trials one after the other and keeps per-process state between them
(parsed demos, robot models, the dynamics model, idle PyBullet clients); every trial must still be
a function of its own inputs: the same trial run alone in a fresh process and after other trials
gives identical records.
"""

import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from extretarget import execute

ROOT = Path(__file__).resolve().parents[1]


def _record(demo: str, scene: str, **kw) -> dict:
    r = execute.run_trial(ROOT / "demos" / demo, ROOT / "scenes" / scene, **kw)
    return r.model_dump(exclude={"wall_time"})


def test_same_trial_alone_and_after_others():
    trial = dict(seed=3, pose_noise=(0.002, 1.0))
    # alone: the first trial of a fresh process (a new physics client, nothing cached)
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        first = pool.submit(_record, "grasping.yaml", "grasping_test.yaml", **trial).result()
    _record("grasping.yaml", "grasping_test.yaml", **trial)
    _record("retrieval.yaml", "retrieval_test.yaml", seed=1)            # other trials in between
    _record("grasping.yaml", "grasping_test.yaml", seed=4, start_jitter=(0.01, 5.0))
    again = _record("grasping.yaml", "grasping_test.yaml", **trial)    # a reused physics client
    assert first["sim_time"] > 1.0 and first["steps"]        # the trial ran its steps
    assert again == first
