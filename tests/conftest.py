"""Shared fixtures: paths of the shipped scenes and demos; where benchmarks write their figures."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "scenes"
DEMOS = ROOT / "demos"

#: Every shipped demo with the test scene it is retargeted onto (paper Tables I and II).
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
]


@pytest.fixture
def root() -> Path:
    return ROOT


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
