"""Benchmark: `generate` throughput, successful episodes per minute with 2 workers, on the
generalization suite's held-out grasping cell (push-pivot-grasp on drawn scenes).

    python -m pytest tests/bench_generate.py -m benchmark -s

Two runs into fresh directories: state only, and two 128x128 RGB cameras (front, wrist) at 10 fps.
The clock runs from the start of `generate` to the dataset written (worker start-up, the trials,
their episode files, the LeRobot files), so it is what a user waits for. Acceptance (issue 29):
>= 100 successful episodes/min state-only, >= 20/min with the cameras. The machine has 2 cores;
another process on them slows this down, so the load average is printed beside the figures.
"""

import os
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SUITE = ROOT / "scenes" / "suites" / "generalization.yaml"


def _rate(tmp_path, name: str, episodes: int, cameras: tuple) -> float:
    from extretarget.dataset.generate import generate

    # $BENCH_GENERATE_OUT keeps the datasets (e.g. for the LeRobot layout tests: $EXTRETARGET_DATASET)
    out = Path(os.environ.get("BENCH_GENERATE_OUT", tmp_path)) / name.replace(" ", "_")
    t0 = time.perf_counter()
    s = generate(SUITE, "grasping", episodes, out, cameras=cameras, image_size=(128, 128),
                 fps=10, workers=2, progress=False)
    wall = time.perf_counter() - t0
    assert s.complete and s.episodes == episodes and not s.errors
    rate = s.episodes / wall * 60.0
    print(f"\n{name}: {s.episodes} successful episodes of {s.trials} trials in {wall:.1f} s = "
          f"{rate:.1f} episodes/min (2 workers; load average {os.getloadavg()[0]:.2f})")
    return rate


@pytest.mark.benchmark
def test_generate_throughput(tmp_path):
    state = _rate(tmp_path, "state-only", 60, ())
    cams = _rate(tmp_path, "two 128x128 cameras", 20, ("front", "wrist"))
    assert state >= 100.0, f"state-only: {state:.1f} episodes/min < 100"
    assert cams >= 20.0, f"two cameras: {cams:.1f} episodes/min < 20"
