"""Benchmark: tag-tracking speed at 640x480 on one core (OpenCV limited to one thread), on frames of
the rendered push-pivot-grasp demo decoded into memory first; detection + per-tag IPPE + fusion +
filter per frame. Reports wall-clock and process-CPU frames per second (the CPU figure is what one
core delivers when the machine is shared).

    python -m pytest tests/bench_perception.py -m benchmark -s
"""

import time

import numpy as np
import pytest

from conftest import SCENES

cv2 = pytest.importorskip("cv2")

from extretarget.perception import synth  # noqa: E402
from extretarget.perception.config import load_camera, load_tags  # noqa: E402
from extretarget.perception.tracker import TagTracker  # noqa: E402


@pytest.mark.benchmark
def test_bench_tracking_speed(tmp_path):
    r = synth.render_demo(SCENES / "grasping_demo.yaml", "grasping", tmp_path, synth.VideoSpec(max_s=4.0))
    cap = cv2.VideoCapture(str(r.video))
    frames = []
    while True:
        ok, img = cap.read()
        if not ok:
            break
        frames.append(img)
    cv2.setNumThreads(1)
    tracker = TagTracker(load_camera(r.camera), load_tags(r.tags))
    seen, best_cpu, best_wall = 0, 0.0, 0.0
    for rep in range(3):
        w0, c0 = time.perf_counter(), time.process_time()
        for k, img in enumerate(frames):
            seen += tracker.update(img, k / 30.0)[0].seen
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        best_wall, best_cpu = max(best_wall, len(frames) / wall), max(best_cpu, len(frames) / cpu)
    print(f"\ntag tracking at 640x480, 1 OpenCV thread, {len(frames)} frames x 3: best {best_wall:.0f} frames/s "
          f"wall clock, {best_cpu:.0f} frames/s of process CPU time; seen in {seen / 3:.0f} of {len(frames)} frames")
    assert seen >= 0.8 * 3 * len(frames)
    assert best_cpu >= 30.0
