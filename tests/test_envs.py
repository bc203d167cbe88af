"""The gymnasium env of the push primitive (`extretarget.envs.push`): gymnasium's own checks, a
random policy's 1000 steps, determinism from the seed, the drawn fixtures in the one world, the
shipped policy through it, and `train-push --effector panda` training in it."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from extretarget.envs.push import ENV_ID, PushPrimitiveEnv, observation_names, suite_push_steps  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def env():
    e = PushPrimitiveEnv()
    yield e
    e.close()


def test_gymnasiums_env_checker_passes(env):
    from gymnasium.utils.env_checker import check_env

    check_env(env, skip_render_check=True)
    assert env.observation_space.shape == (len(observation_names(env.obs_dim)),) == (23,)


def test_registered_and_made_by_id():
    e = gymnasium.make(ENV_ID, max_steps=5)
    try:
        obs, info = e.reset(seed=3)
        assert e.observation_space.contains(obs) and info["step"].split("#")[0] in {
            "avoidance", "storage", "grasping", "retrieval", "grasping_short"}
    finally:
        e.close()


def test_a_random_policy_runs_1000_steps(env):
    """1000 steps of uniform random actions, resetting at each episode's end: every observation in
    the space, finite rewards, the episode's end as gymnasium defines it."""
    rng = np.random.default_rng(0)
    env.action_space.seed(0)
    obs, _ = env.reset(seed=0)
    episodes, t0 = 0, time.perf_counter()
    for k in range(1000):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(r)
        assert set(info) >= {"success", "pos_err", "rot_err"}
        assert not (term and trunc) and (trunc == (env.t >= env.max_steps and not term))
        if term or trunc:
            episodes += 1
            obs, _ = env.reset(seed=int(rng.integers(2 ** 31)))
    print(f"\n1000 random steps: {time.perf_counter() - t0:.1f} s, {episodes} episodes ended")
    assert episodes >= 1000 // env.max_steps - 1


def test_the_same_seed_gives_the_same_episode_whatever_ran_before():
    def rollout(e, seed):
        obs, info = e.reset(seed=seed)
        rng = np.random.default_rng(seed)
        out = [obs]
        for _ in range(20):
            obs, r, term, trunc, _ = e.step(rng.uniform(-1.0, 1.0, 2))
            out.append(np.append(obs, r))
            if term or trunc:
                break
        return info, out

    a, b = PushPrimitiveEnv(), PushPrimitiveEnv()
    try:
        info_a, run_a = rollout(a, 5)
        for s in (7, 11):                   # other episodes (other scenes, objects) in between
            rollout(b, s)
        info_b, run_b = rollout(b, 5)
        assert info_a == info_b
        assert len(run_a) == len(run_b) and all(np.array_equal(x, y) for x, y in zip(run_a, run_b))
        assert rollout(a, 6)[0] != info_a
    finally:
        a.close()
        b.close()


def test_drawn_fixtures_move_in_one_world_per_layout():
    """A scene family moves the wall and obstacles from draw to draw: the world is built once for
    the cell's fixtures and its bodies stand where each drawn scene has them."""
    import pybullet as pb

    e = PushPrimitiveEnv(steps=suite_push_steps(cells=["avoidance"]), max_steps=1)
    try:
        walls = []
        for seed in range(3):
            e.reset(seed=seed)
            scene, b = e.episode.scene, e.backend
            for body, spec in zip(b.fixtures, [scene.wall, *scene.obstacles]):
                p, _ = pb.getBasePositionAndOrientation(body, physicsClientId=b.client)
                assert np.allclose(p, spec.X_WB.translation, atol=1e-6)
            walls.append(scene.wall.x)
        assert len(e._worlds) == 1 and len(set(walls)) == 3
    finally:
        e.close()


def test_pushes_after_another_primitive_start_at_its_goal():
    """Retrieval pushes after a pull: the episode starts where the plan's pull goal leaves the
    object (resting on the ground), not near the scene's start (the family moves it 1.5 cm at most)."""
    from extretarget import geometry
    from extretarget.formats import load_scene

    (step,) = suite_push_steps(cells=["retrieval"])
    assert step.step == 1
    e = PushPrimitiveEnv(steps=[step], max_steps=1)
    try:
        e.reset(seed=0)
        ep = e.episode
        X = ep.X_start
        assert abs(X.translation[2] - geometry.rest_height(X.rotation, ep.scene.object.corners_O)) < 1e-6
        file_start = load_scene(step.scene).with_object(ep.object).initial_pose.X
        assert np.linalg.norm(X.translation[:2] - file_start.translation[:2]) > 0.05
        assert np.allclose(e.backend.object_pose().translation[:2], X.translation[:2], atol=0.01)
    finally:
        e.close()


def test_unknown_cells_are_named():
    with pytest.raises(ValueError, match="nowhere"):
        suite_push_steps(cells=["nowhere"])
    with pytest.raises(ValueError, match="no push"):
        suite_push_steps(cells=["grasping_pivot"])


SHIPPED = ROOT / "policies" / "push.npz"


@pytest.mark.skipif(not SHIPPED.is_file(), reason="no shipped policy")
def test_the_shipped_policy_through_the_env():
    """The evaluator's env path: the shipped policy on env episodes, a result per episode."""
    from extretarget.evaluate.learned_push import env_success
    from extretarget.primitives.push_policy import PushNetwork

    policy = PushNetwork.load(SHIPPED)
    runs = [env_success(policy, episodes=2, seed=0) for _ in range(2)]
    assert len(runs[0]) == 2 and runs[0] == runs[1]            # deterministic policy, seeded episodes
    for name, r in runs[0]:
        assert name.split("#")[0] in {"avoidance", "storage", "grasping", "retrieval", "grasping_short"}
        assert 1 <= r.steps <= 100 and (not r.success or (r.pos_err < 0.02 and r.rot_err < np.radians(15.0)))


def test_train_push_on_the_panda_trains_in_the_env(tmp_path):
    """`train-push --effector panda`, a few hundred steps: the trainer steps the gymnasium env
    through its adapter and ships a policy with the hand's observation."""
    pytest.importorskip("torch")
    from extretarget.learn import ppo
    from extretarget.learn.train import TrainConfig, train
    from extretarget.primitives.push_observation import obs_dim
    from extretarget.primitives.push_policy import PushNetwork

    small = ppo.PPOConfig(horizon=50, envs_per_worker=2, minibatch=50)
    cfg = TrainConfig(minutes=0.05, seed=1, workers=1, eval_every=0.05, n_validation=1, n_heldout=1,
                      effector="panda")
    meta = train(tmp_path / "panda.npz", cfg, small)
    assert meta["training"]["env_steps"] >= 100
    assert meta["observation"]["effector"] == "panda" and meta["evaluation"]["heldout"]["n"] == 1
    assert PushNetwork.load(tmp_path / "panda.npz").obs_dim == obs_dim("panda")
