"""The paper's hardware results, for comparison beside the simulation's.

Source: A. Wu, R. Wang, S. Chen, C. Eppner, C. K. Liu, "One-Shot Transfer of Long-Horizon Extrinsic
Manipulation Through Contact Retargeting", 2024: Sec. VI, Table I (7 standard objects x 5 trials per
task, and the retarget_x ablation), Table II (short-object grasping, retargeting onto cracker from
other demos) and the failure analysis of Sec. VI-D. All numbers are from a real Franka robot.
"""

from __future__ import annotations

from dataclasses import dataclass

CITATION = ("Wu, Wang, Chen, Eppner, Liu: One-Shot Transfer of Long-Horizon Extrinsic Manipulation "
            "Through Contact Retargeting (2024), Sec. VI, Tables I-II")

STANDARD = ("cracker", "cereal", "cocoa", "flapjack", "oat", "seasoning", "wafer")


@dataclass(frozen=True)
class PaperCell:
    """One column (or row) of the paper's tables: successes per object, out of `trials` each."""

    primitives: str
    successes: dict[str, int]
    trials: int = 5
    source: str = "Table I"

    @property
    def k(self) -> int:
        return sum(self.successes.values())

    @property
    def n(self) -> int:
        return self.trials * len(self.successes)


def _table1(*column: int) -> dict[str, int]:
    return dict(zip(STANDARD, column, strict=True))


# Keys are the cell names used in scenes/suites/paper.yaml (a suite cell names its counterpart with
# `paper: KEY`).
CELLS: dict[str, PaperCell] = {
    "avoidance": PaperCell("push-push", _table1(4, 4, 4, 4, 5, 5, 4)),
    "storage": PaperCell("push-pivot-pull", _table1(5, 5, 4, 3, 4, 3, 5)),
    "grasping_pivot": PaperCell("pivot-grasp", _table1(4, 5, 4, 4, 5, 4, 5)),
    "grasping": PaperCell("push-pivot-grasp", _table1(4, 5, 3, 3, 3, 5, 4)),
    "retrieval": PaperCell("pull-push-pivot-grasp", _table1(4, 5, 2, 3, 5, 3, 4)),
    "grasping_ablation": PaperCell("push-pivot-grasp, no retarget_x", _table1(2, 3, 1, 1, 2, 1, 3)),
    "grasping_short": PaperCell("push-pivot-pull-grasp", {"camera": 3, "meat": 4, "onion": 3},
                                source="Table II"),
    # Retargeting onto cracker (5 initial poses) from a grasping demo on another object.
    "retarget_oat": PaperCell("push-pivot-grasp", {"cracker": 5}, source="Table II"),
    "retarget_salt": PaperCell("push-pivot-grasp", {"cracker": 5}, source="Table II"),
    "retarget_coffee": PaperCell("push-pivot-grasp", {"cracker": 5}, source="Table II"),
    "retarget_chocolate": PaperCell("push-pivot-grasp", {"cracker": 5}, source="Table II"),
}

# Sec. VI-D: failure rate of each primitive over the experiments of Sec. VI-A (Table I's five task
# columns and Table II's short objects), standard and short objects separately. The paper gives rates
# only, not counts or how an attempt is counted.
FAILURE_RATES: dict[str, dict[str, float]] = {
    "push": {"standard": 0.075, "short": 0.0},
    "pull": {"standard": 0.045, "short": 0.182},
    "pivot": {"standard": 0.096, "short": 0.154},
    "grasp": {"standard": 0.066, "short": 0.10},
}

# Stated overall rates (Sec. VI-A): used by the tests to check the cells above were typed correctly.
OVERALL = {"avoidance": 0.857, "storage": 0.829, "grasping_pivot": 0.886, "grasping": 0.771,
           "retrieval": 0.743, "grasping_ablation": 0.371, "grasping_short": 0.667}
