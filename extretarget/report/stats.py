"""Success-rate statistics: Wilson score intervals and Fisher's exact test (both from scipy)."""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

from scipy import stats

from ..formats import TrialResult

CONFIDENCE = 0.95


def wilson(k: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion k/n (no continuity correction); NaNs for n = 0."""
    if n == 0:
        return (math.nan, math.nan)
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=confidence, method="wilson")
    return (float(ci.low), float(ci.high))


def fisher(k1: int, n1: int, k2: int, n2: int) -> float:
    """Two-sided Fisher exact test p-value of k1/n1 vs k2/n2 successes."""
    if n1 == 0 or n2 == 0:
        return math.nan
    return float(stats.fisher_exact([[k1, n1 - k1], [k2, n2 - k2]], alternative="two-sided").pvalue)


@dataclass(frozen=True)
class Rate:
    """k successes of n finished trials (planned: how many the suite asked for)."""

    k: int
    n: int
    planned: int | None = None

    @property
    def rate(self) -> float:
        return self.k / self.n if self.n else math.nan

    @property
    def ci(self) -> tuple[float, float]:
        return wilson(self.k, self.n)

    @property
    def complete(self) -> bool:
        return self.planned is None or self.n >= self.planned

    def __add__(self, other: "Rate") -> "Rate":
        planned = None if self.planned is None or other.planned is None else self.planned + other.planned
        return Rate(self.k + other.k, self.n + other.n, planned)

    def frac(self) -> str:
        """`k/n`, starred when fewer trials finished than were planned."""
        return f"{self.k}/{self.n}" + ("" if self.complete else "*")

    def pct(self) -> str:
        return "-" if not self.n else f"{100 * self.rate:.1f}%"

    def pct_ci(self) -> str:
        if not self.n:
            return "-"
        lo, hi = self.ci
        return f"{100 * self.rate:.1f}% [{100 * lo:.1f}, {100 * hi:.1f}]"

    def as_dict(self) -> dict:
        lo, hi = self.ci
        out = {"k": self.k, "n": self.n, "rate": _num(self.rate), "wilson95": [_num(lo), _num(hi)]}
        if self.planned is not None:
            out["planned"] = self.planned
        return out


def _num(x: float) -> float | None:
    """JSON has no NaN: None instead."""
    return None if math.isnan(x) else round(x, 6)


def pvalue_str(p: float) -> str:
    if math.isnan(p):
        return "-"
    return f"{p:.2g}" if p < 0.001 else f"{p:.3f}"


def failure_counts(trials: list[TrialResult]) -> dict:
    """Per primitive: attempts (executions) and failures; per failed trial: the primitive that ended it."""
    attempts, failures, ended = Counter(), Counter(), Counter()
    reasons = Counter()
    for t in trials:
        for s in t.steps:
            attempts[s.primitive] += 1
            failures[s.primitive] += not s.success
        if t.success or t.failed_primitive == "task_goal":   # every step succeeded: the goal judged
            attempts["task_goal"] += 1
            failures["task_goal"] += not t.success
        if t.success:
            continue
        p = t.failed_primitive
        if p is None:
            reasons[t.failure_reason or "unknown"] += 1
            continue
        ended[p] += 1
        if p != "task_goal" and not any(s.primitive == p and not s.success for s in t.steps):
            attempts[p] += 1  # the failing execution was not among the recorded steps
            failures[p] += 1
    return {"attempts": dict(attempts), "failures": dict(failures), "ended": dict(ended),
            "unattributed": dict(reasons)}
