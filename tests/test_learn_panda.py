"""The shipped push policy on the simulated Panda, behind the push primitive's interface."""

from __future__ import annotations

from pathlib import Path

import pytest

from extretarget.learn.evaluate import panda_tasks, panda_trial

SHIPPED = Path(__file__).resolve().parents[1] / "policies" / "push.npz"
pytestmark = pytest.mark.skipif(not SHIPPED.is_file(), reason="no shipped policy")


@pytest.mark.parametrize("index", [0, 10])          # one goal at the wall, one in the open
def test_learned_push_on_the_panda(index):
    name, task = panda_tasks(20, objects=["cracker"])[index]
    assert task.at_wall == (index < 10)
    r = panda_trial(name, task, "learned", index)
    assert r.success, r.reason
    assert r.pos_err <= 0.02 and r.rot_err_deg <= 14.33


def test_learned_push_needs_a_policy_file(tmp_path):
    from extretarget.learn.policy import PolicyError
    from extretarget.learn.push_controller import LearnedPushController

    with pytest.raises(PolicyError, match="not found"):
        LearnedPushController(tmp_path / "none.npz")
