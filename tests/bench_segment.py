"""Benchmark: segmentation of every shipped demo, clean and as 20 noisy copies each (3 mm / 2 deg
tracker noise, 10% of the samples dropped), against the demo's own labels and switch times.

    python -m pytest tests/bench_segment.py -m benchmark -s
"""

import numpy as np
import pytest

from conftest import DEMOS
from extretarget.demos import record, segment
from extretarget.formats import load_demo

COPIES = 20


@pytest.mark.benchmark
def test_bench_segment_shipped_demos():
    rows, worst, all_ok = [], 0.0, True
    for path in sorted(DEMOS.glob("*.yaml")):
        demo = load_demo(path)
        truth = np.asarray(demo.switch_times)
        t, xyz, quat = demo.trajectory.arrays
        errs, labels_ok = [], 0
        for copy in range(COPIES + 1):          # copy 0: the shipped track as it is
            tc, xc, qc = (t, xyz, quat) if copy == 0 else record.corrupt(t, xyz, quat, (0.003, 2.0), 0.1, copy)
            res = segment.segment_track(tc, xc, qc, demo.scene_model, labels=None)
            labels_ok += res.proposed == demo.primitives
            if len(res.switch_times) == len(truth):
                errs.append(np.max(np.abs(np.asarray(res.switch_times) - truth)))
            else:
                errs.append(np.inf)
        errs = np.asarray(errs)
        worst = max(worst, float(errs.max()))
        all_ok &= labels_ok == COPIES + 1 and bool(np.all(errs <= 0.25))
        rows.append(f"{path.stem:20s} {'-'.join(demo.primitives):24s} clean {errs[0]:.3f} s  noisy mean "
                    f"{errs[1:].mean():.3f} max {errs[1:].max():.3f} s  labels {labels_ok}/{COPIES + 1}")
    print("\n" + "\n".join(rows) + f"\nworst switch-time error {worst:.3f} s")
    assert all_ok
