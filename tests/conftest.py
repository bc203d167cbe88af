"""Shared fixtures: paths of the shipped scenes and demos."""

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
