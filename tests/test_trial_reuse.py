"""A trial's record does not depend on what ran before it in the same worker process.

A suite worker runs many trials one after the other and keeps per-process state between them
(parsed demos, robot models, the retargeting and dynamics models); every trial must still be a
function of its own inputs: the same trial run first and after other trials gives identical records.
"""

from pathlib import Path

from extretarget import execute

ROOT = Path(__file__).resolve().parents[1]


def _record(demo: str, scene: str, **kw) -> dict:
    r = execute.run_trial(ROOT / "demos" / demo, ROOT / "scenes" / scene, **kw)
    return r.model_dump(exclude={"wall_time"})


def test_same_trial_alone_and_after_others():
    first = _record("grasping.yaml", "grasping_test.yaml", seed=3, pose_noise=(0.002, 1.0))
    _record("retrieval.yaml", "retrieval_test.yaml", seed=1)            # other trials in between
    _record("grasping.yaml", "grasping_test.yaml", seed=4, start_jitter=(0.01, 5.0))
    again = _record("grasping.yaml", "grasping_test.yaml", seed=3, pose_noise=(0.002, 1.0))
    assert first["sim_time"] > 1.0 and first["steps"]        # the trial ran its steps
    assert again == first
