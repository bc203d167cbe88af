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


def test_panda_env_runs_the_learned_push_on_the_arm():
    """The Panda training env: the same observation, tasks and reward as the floating envs, after
    the controller's own approach; episodes end within the step limit."""
    import numpy as np

    from extretarget.learn.env import EPISODE_STEPS, heldout_tasks, make_env, obs_dim

    env = make_env("panda", seed=0)
    try:
        task = heldout_tasks(1)[0]
        obs = env.reset(task)
        assert obs.shape == (obs_dim("panda"),) == (obs_dim("hand"),) and np.all(np.isfinite(obs))
        # After the approach the TCP is down beside the object, 4 cm off its outline (obs 13).
        assert 0.0 < obs[13] < 0.06
        X0 = env.backend.object_pose()
        for k in range(EPISODE_STEPS):
            obs, r, term, trunc, info = env.step(np.zeros(2))
            assert np.isfinite(r) and not term
        assert trunc and not info["success"]
        # Standing still moved nothing: the arm holds its place under impedance.
        assert np.linalg.norm(env.backend.object_pose().translation - X0.translation) < 0.005
    finally:
        env.close()


def test_trials_run_the_policy_they_are_given(tmp_path):
    from extretarget.execute import run_trial
    from extretarget.learn.policy import PolicyError

    root = Path(__file__).resolve().parents[1]
    with pytest.raises(PolicyError, match="none.npz"):
        run_trial(root / "demos/grasping.yaml", root / "scenes/grasping_test.yaml", push="learned",
                  push_policy=tmp_path / "none.npz")
