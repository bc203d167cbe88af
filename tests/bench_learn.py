"""Benchmarks of the learned push (run with `python -m pytest tests/bench_learn.py -m benchmark -s`):
env throughput, the shipped policy on the 200 held-out tasks with its floating effector (reproducing
its metadata),
and the Panda acceptance (7 standard objects x 20 goals, learned vs designed)."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest

from extretarget.learn.rollout import make_env
from extretarget.evaluate.learned_push import panda_table, panda_trial, panda_tasks
from extretarget.learn.rollout import floating_success, policy_effector, summarise
from extretarget.primitives.push_policy import PushNetwork

SHIPPED = Path(__file__).resolve().parents[1] / "policies" / "push.npz"
pytestmark = pytest.mark.benchmark


@pytest.mark.parametrize("effector, floor", [("fingertip", 500), ("hand", 500), ("panda", 100)])
def test_env_throughput(effector, floor):
    env = make_env(effector, seed=0)
    rng = np.random.default_rng(0)
    env.reset()
    n, t = 2000, time.perf_counter()
    for _ in range(n):
        *_, term, trunc, _ = env.step(rng.uniform(-1, 1, 2))
        if term or trunc:
            env.reset()
    rate = n / (time.perf_counter() - t)
    env.close()
    print(f"\n{effector} env: {rate:,.0f} control steps/s on one core (resets included)")
    assert rate > floor


@pytest.mark.skipif(not SHIPPED.is_file(), reason="no shipped policy")
def test_shipped_policy_heldout_floating():
    pol = PushNetwork.load(SHIPPED)
    res = summarise(floating_success(pol))
    print(f"\nheld-out, floating {policy_effector(pol)}:", res)
    ev = pol.meta["evaluation"]
    recorded = (ev["heldout"] if "heldout" in ev else ev["fingertip_heldout"])["success"]
    # Deterministic policy and tasks; PyBullet's contact warm starts differ with the episode order.
    assert abs(res["success"] - recorded) <= 2.5


@pytest.mark.skipif(not SHIPPED.is_file(), reason="no shipped policy")
def test_panda_acceptance_learned_vs_designed():
    pol = PushNetwork.load(SHIPPED)
    tasks = panda_tasks(20)
    results = [panda_trial(n, t, c, i, policy=pol) for c in ("learned", "designed")
               for i, (n, t) in enumerate(tasks)]
    print("\n" + panda_table(results))
    rate = {c: np.mean([r.success for r in results if r.controller == c]) for c in ("learned", "designed")}
    print(json.dumps(rate))
    assert rate["learned"] >= 0.95 and rate["learned"] > rate["designed"]
