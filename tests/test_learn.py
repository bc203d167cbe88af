"""Learned push (issue 6): training env, tasks, PPO pieces, numpy inference, shipped policy, Panda."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from extretarget.learn.env import Judge, PushEnv, PushTask, heldout_tasks, sample_object, sample_task, training_scene
from extretarget.primitives.push_observation import (HAND_CLEARANCE, OBS_DIM, OBS_NAMES, REACH, Observer, obs_dim,
                                                     obs_layout, obs_names, planar, within_reach, wrap)
from extretarget.primitives.push_policy import PolicyError, PushNetwork

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "policies" / "push.npz"


@pytest.fixture(scope="module")
def env():
    e = PushEnv(seed=3)
    yield e
    e.close()


def test_heldout_tasks_are_fixed_and_within_spec():
    a, b = heldout_tasks(60), heldout_tasks(60)
    scene = training_scene()
    assert all(np.allclose(x.X_goal.homogeneous, y.X_goal.homogeneous) for x, y in zip(a, b))
    for t in a:
        (ps, ys), (pg, yg) = planar(t.X_start), planar(t.X_goal)
        assert 0.05 - 1e-9 <= np.linalg.norm(pg - ps) <= 0.30 + 1e-9
        assert abs(wrap(yg - ys)) <= math.pi / 4 + 1e-9
        clear = scene.wall_clearance(t.X_goal, t.obj)
        if t.at_wall:
            assert -1e-9 <= clear <= 0.01 + 1e-9
        else:
            assert clear >= 0.08
        assert scene.wall_clearance(t.X_start, t.obj) >= 0.01
    frac = np.mean([t.at_wall for t in heldout_tasks()])
    assert 0.3 <= frac <= 0.5
    # Training draws other tasks than the held-out set.
    train = sample_task(np.random.default_rng(0), scene, sample_object(np.random.default_rng(0)))
    assert not any(np.allclose(train.X_goal.homogeneous, t.X_goal.homogeneous) for t in a)


def test_open_goals_reach_out_to_open_x_max_and_no_farther():
    rng = np.random.default_rng(5)
    scene = training_scene()
    for x_max in (0.52, 0.66):
        xs = [sample_task(rng, scene, sample_object(rng), at_wall=False, open_x_max=x_max).X_goal.translation[0]
              for _ in range(80)]
        # (Short of 0.66: an open goal also keeps 8 cm from the wall at 0.75.)
        assert 0.35 <= min(xs) and max(xs) <= x_max and max(xs) > min(x_max - 0.05, 0.56)
    # The default is the held-out tasks' space: heldout_tasks() is unchanged by the option.
    same = heldout_tasks(20, open_x_max=0.52)
    assert all(np.allclose(x.X_goal.homogeneous, y.X_goal.homogeneous) for x, y in zip(same, heldout_tasks(20)))
    assert max(t.X_goal.translation[0] for t in heldout_tasks(100, open_x_max=0.66) if not t.at_wall) > 0.52


def test_within_reach_fades_out_only_the_outward_velocity():
    p = np.array([REACH, 0.0])
    assert np.allclose(within_reach(np.array([0.1, 0.05]), p), [0.0, 0.05])     # outward part gone
    assert np.allclose(within_reach(np.array([-0.1, 0.05]), p), [-0.1, 0.05])   # inward kept
    assert np.allclose(within_reach(np.array([0.1, 0.0]), np.array([REACH - 0.03, 0.0])), [0.1, 0.0])
    assert np.allclose(within_reach(np.array([0.1, 0.0]), np.array([REACH - 0.01, 0.0])), [0.05, 0.0])


def test_fingertip_with_reach_stops_at_the_arms_reach():
    e = PushEnv(seed=6, reach=True)
    try:
        e.reset(_straight_task(e, math.pi / 2))
        for _ in range(60):
            e.step(np.array([0.0, -1.0]))
        r = float(np.linalg.norm(e.tip_xy()))
        assert REACH - 0.02 < r < REACH + 0.005
    finally:
        e.close()


def test_settled_success_needs_the_object_at_rest_in_the_goal():
    obj = sample_object(None, "cracker", randomise=False)
    G = pin.SE3(np.eye(3), np.array([0.5, 0.0, 0.5 * obj.extents[2]]))
    obs = Observer(G, obj, None)
    moving = pin.SE3(np.eye(3), G.translation + [0.005, 0.0, 0.0])   # 5 cm/s at 10 Hz
    for settle, expect in ((False, True), (True, False)):
        judge = Judge(obs, G, np.zeros(2), settle=settle)
        assert judge(moving, np.zeros(2), 1)[1] is expect
    judge = Judge(obs, G, np.zeros(2), settle=True)
    judge(moving, np.zeros(2), 1)
    still = pin.SE3(np.eye(3), moving.translation + [0.0005, 0.0, 0.0])
    assert judge(still, np.zeros(2), 2)[1]                      # inside and at rest


def test_domain_randomisation_ranges():
    rng = np.random.default_rng(1)
    objs = [sample_object(rng) for _ in range(200)]
    masses = [o.mass for o in objs]
    assert 0.12 <= min(masses) and max(masses) <= 0.6
    assert all(0.35 <= o.friction <= 0.65 for o in objs)
    tasks = [sample_task(rng, training_scene(), o) for o in objs[:50]]
    assert any(t.latency_steps for t in tasks) and any(t.pose_noise[0] > 0 for t in tasks)


def test_observation_has_no_object_identity():
    # Two different catalogue objects of the same size at the same pose observe identically.
    a, b = sample_object(None, "cracker", randomise=False), sample_object(None, "cracker", randomise=False)
    b = b.model_copy(update={"name": "other", "mass": 0.2, "friction": 0.4})
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03]))
    G = pin.SE3(np.eye(3), np.array([0.6, 0.0, 0.03]))
    oa = Observer(G, a, None)(X, np.array([0.3, 0.0]), np.zeros(2))
    ob = Observer(G, b, None)(X, np.array([0.3, 0.0]), np.zeros(2))
    assert oa.shape == (OBS_DIM,) == (len(OBS_NAMES),)
    assert np.array_equal(oa, ob)


def test_hand_observation_adds_its_yaw_modulo_a_half_turn():
    obj = sample_object(None, "cracker", randomise=False)
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03]))
    G = pin.SE3(pin.exp3(np.array([0.0, 0.0, 0.3])), np.array([0.6, 0.0, 0.03]))
    o = [Observer(G, obj, None, hand_yaw=y)(X, np.array([0.3, 0.0]), np.zeros(2)) for y in (0.5, 0.5 + math.pi, 1.0)]
    assert o[0].shape == (obs_dim("hand"),) == (len(obs_names("hand")),) == (OBS_DIM + 2,)
    assert np.allclose(o[0], o[1], atol=1e-6) and not np.allclose(o[0], o[2])
    assert np.allclose(o[0][-2:], [math.sin(2 * 0.2), math.cos(2 * 0.2)], atol=1e-6)   # in the goal frame
    assert np.array_equal(o[0][:OBS_DIM], o[2][:OBS_DIM])


def test_reach_inputs_say_how_far_goal_and_effector_are_inside_the_reach():
    obj = sample_object(None, "cracker", randomise=False)
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03]))
    G = pin.SE3(pin.exp3(np.array([0.0, 0.0, 0.5])), np.array([0.6, 0.3, 0.03]))
    tip = np.array([0.3, 0.1])
    o = Observer(G, obj, None, hand_yaw=0.2, reach=0.74)(X, tip, np.zeros(2))
    names = obs_names("hand", reach=True)
    assert o.shape == (len(names),) == (obs_dim("hand") + 4,) and obs_layout(len(names)) == (True, False, True)
    r = dict(zip(names, o))
    out_G = np.array([[math.cos(0.5), math.sin(0.5)], [-math.sin(0.5), math.cos(0.5)]]) @ (np.array([0.6, 0.3]) / math.hypot(0.6, 0.3))
    assert r["reach_goal_margin"] == pytest.approx(0.74 - math.hypot(0.6, 0.3), abs=1e-6)
    assert r["reach_tip_margin"] == pytest.approx(0.74 - math.hypot(0.3, 0.1), abs=1e-6)
    assert [r["reach_nx_G"], r["reach_ny_G"]] == pytest.approx(out_G.tolist(), abs=1e-6)
    # The other inputs are the hand policy's.
    assert np.array_equal(o[:obs_dim("hand")], Observer(G, obj, None, hand_yaw=0.2)(X, tip, np.zeros(2)))


def test_moved_walls_stand_elsewhere_for_open_goals_only_and_the_env_moves_the_wall_body():
    import pybullet as pb

    rng = np.random.default_rng(2)
    scene = training_scene()
    tasks = [sample_task(rng, scene, sample_object(rng), wall_x=(0.78, 0.85)) for _ in range(30)]
    assert all((t.wall is None) == t.at_wall for t in tasks)
    assert all(0.78 <= t.wall.x <= 0.85 and scene.wall_clearance(t.X_goal, t.obj) is not None
               for t in tasks if not t.at_wall)
    assert all(t.wall is None for t in heldout_tasks(20))       # the default space moves no wall
    # Half the tasks with a moved wall start along it (within 0.3 rad), the rest anywhere.
    rng = np.random.default_rng(3)
    open_ = [t for t in (sample_task(rng, scene, sample_object(rng), at_wall=False, wall_x=(0.78, 0.85))
                         for _ in range(200))]
    d = np.array([t.X_start.translation[:2] - t.X_goal.translation[:2] for t in open_])
    along = np.abs(d[:, 0]) <= np.sin(0.3) * np.linalg.norm(d, axis=1) + 1e-9
    assert 0.5 < along.mean() < 0.75
    env = PushEnv(seed=1, effector="hand", sees_reach=True, wall_x=(0.78, 0.85))
    try:
        for t in [next(t for t in tasks if not t.at_wall), next(t for t in tasks if t.at_wall)]:
            o = env.reset(t)
            wall = t.wall or scene.wall
            x = pb.getBasePositionAndOrientation(env.world.fixtures[0], physicsClientId=env.client)[0][0]
            assert x == pytest.approx(wall.x + 0.5 * wall.thickness)
            wall_dist = dict(zip(obs_names("hand", reach=True), o))["wall_dist_G"]
            assert wall_dist == pytest.approx(min(wall.x - t.X_goal.translation[0], 0.4), abs=1e-6)
    finally:
        env.close()


@pytest.fixture(scope="module")
def hand_env():
    e = PushEnv(seed=4, effector="hand", max_dist=0.4)
    yield e
    e.close()


def _straight_task(env, yaw_tip: float = 0.0) -> PushTask:
    """The cracker at (0.5, 0), the TCP 11 cm from its centre at bearing `yaw_tip` + pi."""
    obj = sample_object(None, "cracker", randomise=False)
    X = pin.SE3(np.eye(3), np.array([0.5, 0.0, 0.5 * obj.extents[2]]))
    G = pin.SE3(np.eye(3), np.array([0.6, 0.0, 0.5 * obj.extents[2]]))
    p_tip = X.translation[:2] - 0.16 * np.array([math.cos(yaw_tip), math.sin(yaw_tip)])
    return PushTask(obj, X, G, False, p_tip)


def test_hand_effector_is_the_panda_hand_turned_toward_the_object(hand_env):
    import pybullet as pb

    for yaw in (0.0, math.pi / 2):
        task = _straight_task(hand_env, yaw)
        hand_env.reset(task)
        assert hand_env.hand_yaw == pytest.approx(yaw)
        lo, hi = (np.array(v) for v in pb.getAABB(hand_env.tip, 1, physicsClientId=hand_env.client))
        z = 0.5 * task.obj.extents[2]
        # panda.urdf: fingertips 7.2 mm below the TCP, hand top 13.1 cm above it, the hand 6.3 cm
        # thick along its x (toward the object) and 20.4 cm wide along the closing axis (Bullet's
        # AABB adds its collision margin, ~2 mm a side).
        assert lo[2] == pytest.approx(z - 0.0072 - 0.002, abs=1.5e-3)
        assert hi[2] == pytest.approx(z + 0.131 + 0.002, abs=1.5e-3)
        size = hi[:2] - lo[:2] - 0.004
        thick, wide = (size[0], size[1]) if yaw == 0.0 else (size[1], size[0])
        assert thick == pytest.approx(0.063, abs=3e-3) and wide == pytest.approx(0.204, abs=3e-3)
        assert np.allclose(hand_env.tip_xy(), task.p_tip)
    assert HAND_CLEARANCE == pytest.approx(0.105 - 0.066)


def test_hand_starts_clear_of_the_object_and_wall(hand_env):
    moved = 0
    for task in heldout_tasks(60):
        hand_env.reset(task)
        assert not hand_env._touching()
        p = hand_env.tip_xy()
        d = task.X_start.translation[:2] - p
        assert math.atan2(d[1], d[0]) == pytest.approx(hand_env.hand_yaw)      # x axis at the object
        moved += not np.allclose(p, task.p_tip)
    assert 0 < moved < 30


def test_hand_effector_pushes_straight_ahead_and_stays_within_reach(hand_env):
    hand_env.reset(_straight_task(hand_env))
    for _ in range(30):
        *_, term, _, info = hand_env.step(np.array([1.0, 0.0]))
        if term:
            break
    assert info["success"]
    # Outward along +y from (0.5, 0): stops at the reach limit, not at the 9 m the commands ask for.
    hand_env.reset(_straight_task(hand_env, math.pi / 2))
    for _ in range(60):
        hand_env.step(np.array([0.0, -1.0]))
    r = float(np.linalg.norm(hand_env.tip_xy()))
    assert REACH - 0.02 < r < REACH + 0.005


def test_fingertip_pushes_the_box_to_a_goal_straight_ahead(env):
    task = env.sample()
    h = task.obj.extents
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.5 * h[2]]))
    G = pin.SE3(np.eye(3), np.array([0.58, 0.0, 0.5 * h[2]]))
    t = replace(task, X_start=X, X_goal=G, p_tip=np.array([0.45 - 0.5 * h[0] - 0.03, 0.0]),
                pose_noise=(0.0, 0.0), latency_steps=0)
    obs = env.reset(t)
    assert np.all(np.isfinite(obs))
    total = 0.0
    for _ in range(40):
        obs, r, term, trunc, info = env.step(np.array([1.0, 0.0]))
        total += r
        if term:
            break
    assert info["success"] and term and not trunc
    assert total > 10.0          # progress + success bonus
    # Only the commanded direction moved the box: it stayed on its line and did not turn.
    Xo = env.world.object_pose()
    assert abs(Xo.translation[1]) < 0.01 and abs(planar(Xo)[1]) < 0.1


def test_episode_is_truncated_at_the_time_limit(env):
    env.reset(heldout_tasks(1)[0])
    for k in range(100):
        _, _, term, trunc, _ = env.step(np.zeros(2))
        assert not term
    assert trunc


def test_running_mean_std_and_gae():
    torch = pytest.importorskip("torch")  # noqa: F841
    from extretarget.learn import ppo

    rms = ppo.RunningMeanStd((3,))
    x = np.random.default_rng(0).normal(2.0, 3.0, (500, 3))
    for chunk in np.split(x, 5):
        rms.update(chunk)
    assert np.allclose(rms.mean, x.mean(0), atol=1e-6) and np.allclose(rms.var, x.var(0), rtol=1e-3)
    # One env, rewards 1, no value: advantages are the discounted sums, cut at the episode end.
    r = np.ones((3, 1), np.float32)
    adv, ret = ppo.gae(r, np.zeros((3, 1), np.float32), np.array([[0], [1], [0]], np.float32),
                       np.zeros(1, np.float32), 0.9, 1.0)
    assert np.allclose(adv[:, 0], [1.9, 1.0, 1.0])


def test_numpy_policy_matches_torch_actor(tmp_path):
    pytest.importorskip("torch")
    import torch

    from extretarget.learn import ppo
    from extretarget.learn.train import export

    torch.manual_seed(0)
    model = ppo.ActorCritic(OBS_DIM, 2, ppo.PPOConfig())
    for p in model.actor.parameters():          # non-trivial output layer
        torch.nn.init.normal_(p, std=0.2)
    rms = ppo.RunningMeanStd((OBS_DIM,))
    rms.update(np.random.default_rng(0).normal(0.5, 2.0, (100, OBS_DIM)))
    export(tmp_path / "p.npz", model, rms, {"kind": "test"})
    pol = PushNetwork.load(tmp_path / "p.npz")
    assert pol.meta == {"kind": "test"}
    obs = np.random.default_rng(1).normal(0.5, 2.0, (16, OBS_DIM))
    with torch.no_grad():
        ref = model.actor(torch.as_tensor(rms.normalise(obs))).numpy().clip(-1, 1)
    assert np.allclose(pol(obs), ref, atol=1e-5)
    assert np.allclose(pol(obs[0]), ref[0], atol=1e-5)
    # Loaded without pickle: an object array is refused.
    np.savez(tmp_path / "bad.npz", obs_mean=np.array([object()], dtype=object))
    with pytest.raises(PolicyError):
        PushNetwork.load(tmp_path / "bad.npz")
    with pytest.raises(PolicyError):
        PushNetwork.load(tmp_path / "missing.npz")


def test_training_smoke_writes_policy_log_and_curve(tmp_path):
    pytest.importorskip("torch")
    from extretarget.learn import ppo
    from extretarget.learn.train import TrainConfig, train

    small = ppo.PPOConfig(horizon=8, envs_per_worker=2, minibatch=8)
    cfg = TrainConfig(minutes=0.04, seed=1, workers=1, eval_every=0.02, n_validation=2, n_heldout=2)
    meta = train(tmp_path / "push.npz", cfg, small)
    assert (tmp_path / "push.npz").is_file() and (tmp_path / "push_curve.png").is_file()
    rows = (tmp_path / "push_train" / "progress.csv").read_text().splitlines()
    assert len(rows) >= 2 and rows[0].startswith("minutes,env_steps")
    assert len(meta["curve"]) >= 1 and meta["training"]["env_steps"] > 0
    assert PushNetwork.load(tmp_path / "push.npz").obs_dim == OBS_DIM
    assert json.loads((tmp_path / "push.json").read_text())["observation"]["dim"] == OBS_DIM
    # Fine-tuned on the hand from that run's checkpoint.
    hand = replace(cfg, effector="hand", init=str(tmp_path / "push_train" / "checkpoint.pt"))
    meta = train(tmp_path / "hand.npz", hand, small)
    assert meta["observation"]["effector"] == "hand" and meta["evaluation"]["effector"] == "hand"
    assert PushNetwork.load(tmp_path / "hand.npz").obs_dim == obs_dim("hand")


def test_fine_tuning_starts_from_the_checkpoints_policy(tmp_path):
    pytest.importorskip("torch")
    import torch

    from extretarget.learn import ppo
    from extretarget.learn.train import load_checkpoint

    torch.manual_seed(0)
    cfg = ppo.PPOConfig()
    finger = ppo.ActorCritic(OBS_DIM, 2, cfg)
    for p in finger.parameters():
        torch.nn.init.normal_(p, std=0.2)
    rng = np.random.default_rng(0)
    torch.save({"model": finger.state_dict(), "obs_mean": torch.as_tensor(rng.normal(size=OBS_DIM)),
                "obs_var": torch.as_tensor(rng.uniform(0.5, 2.0, OBS_DIM)), "ret_var": torch.tensor(3.0)},
               tmp_path / "checkpoint.pt")
    hand = ppo.ActorCritic(obs_dim("hand"), 2, cfg)
    obs_rms, ret_rms = ppo.RunningMeanStd((obs_dim("hand"),)), ppo.RunningMeanStd()
    assert load_checkpoint(tmp_path / "checkpoint.pt", hand, obs_rms, ret_rms, obs_names("hand")) == OBS_DIM
    obs = rng.normal(size=(8, obs_dim("hand")))
    with torch.no_grad():
        old = finger.actor(torch.as_tensor((obs[:, :OBS_DIM] - obs_rms.mean[:OBS_DIM])
                                           / np.sqrt(obs_rms.var[:OBS_DIM] + 1e-8), dtype=torch.float32))
        new = hand.actor(torch.as_tensor(obs_rms.normalise(obs)))
        val_old = finger.value(torch.as_tensor((obs[:, :OBS_DIM] - obs_rms.mean[:OBS_DIM])
                                               / np.sqrt(obs_rms.var[:OBS_DIM] + 1e-8), dtype=torch.float32))
        val_new = hand.value(torch.as_tensor(obs_rms.normalise(obs)))
    # The hand's yaw inputs start at zero weight: same actions and values whatever the hand's yaw.
    assert np.allclose(old.numpy(), new.numpy(), atol=1e-5) and np.allclose(val_old, val_new, atol=1e-4)
    assert float(ret_rms.var) == pytest.approx(3.0)
    # A hand checkpoint cannot seed a fingertip policy (it would drop inputs).
    torch.save({"model": hand.state_dict(), "obs_mean": torch.zeros(obs_dim("hand")),
                "obs_var": torch.ones(obs_dim("hand")), "ret_var": torch.tensor(1.0), "effector": "hand"},
               tmp_path / "hand.pt")
    with pytest.raises(ValueError, match="inputs"):
        load_checkpoint(tmp_path / "hand.pt", finger, ppo.RunningMeanStd((OBS_DIM,)), ret_rms, obs_names("fingertip"))
    # Nor a fingertip policy with obstacles (its 22nd input would be an obstacle's, not the hand's yaw).
    with pytest.raises(ValueError, match="do not begin the new observation"):
        load_checkpoint(tmp_path / "hand.pt", ppo.ActorCritic(obs_dim("fingertip", True), 2, cfg),
                        ppo.RunningMeanStd((obs_dim("fingertip", True),)), ret_rms, obs_names("fingertip", True))


def test_starting_from_a_policy_file_keeps_its_actions_and_warms_the_critic_alone(tmp_path):
    pytest.importorskip("torch")
    import torch

    from extretarget.learn import ppo
    from extretarget.learn.train import export, load_policy

    torch.manual_seed(1)
    cfg = ppo.PPOConfig(minibatch=8)
    finger = ppo.ActorCritic(OBS_DIM, 2, cfg)
    for p in finger.actor.parameters():
        torch.nn.init.normal_(p, std=0.2)
    rms = ppo.RunningMeanStd((OBS_DIM,))
    rms.update(np.random.default_rng(2).normal(0.3, 1.5, (50, OBS_DIM)))
    export(tmp_path / "p.npz", finger, rms, {})
    hand = ppo.ActorCritic(obs_dim("hand"), 2, cfg)
    hand_rms = ppo.RunningMeanStd((obs_dim("hand"),))
    assert load_policy(tmp_path / "p.npz", hand, hand_rms, std=0.09, names=obs_names("hand")) == OBS_DIM
    obs = np.random.default_rng(3).normal(0.3, 1.5, (8, obs_dim("hand")))
    want = PushNetwork.load(tmp_path / "p.npz")(obs[:, :OBS_DIM])
    with torch.no_grad():
        got = hand.actor(torch.as_tensor(hand_rms.normalise(obs))).numpy().clip(-1, 1)
    assert np.allclose(got, want, atol=1e-5)
    assert float(hand.log_std.detach().exp().mean()) == pytest.approx(0.09)
    # Critic warm-up: one update with actor=False moves the critic only.
    before = [p.detach().clone() for p in hand.actor.parameters()] + [hand.log_std.detach().clone()]
    critic0 = [p.detach().clone() for p in hand.critic.parameters()]
    batch = {"obs": hand_rms.normalise(obs), "act": np.zeros((8, 2), np.float32), "logp": np.zeros(8, np.float32),
             "adv": np.linspace(-1, 1, 8).astype(np.float32), "ret": np.ones(8, np.float32)}
    ppo.update(hand, torch.optim.Adam(hand.parameters(), lr=1e-3), batch, cfg, np.random.default_rng(0), actor=False)
    after = list(hand.actor.parameters()) + [hand.log_std]
    assert all(torch.equal(a, b) for a, b in zip(before, after))
    assert not all(torch.equal(a, b) for a, b in zip(critic0, hand.critic.parameters()))


@pytest.mark.parametrize("path", sorted((ROOT / "policies").glob("*.npz")), ids=lambda p: p.name)
def test_policies_metadata_and_inference(path):
    pol = PushNetwork.load(path)
    meta = json.loads(path.with_suffix(".json").read_text())
    effector = meta["observation"].get("effector", "fingertip")
    obstacles = meta["observation"].get("obstacles", False)
    assert pol.obs_dim == meta["observation"]["dim"] == obs_dim(effector, obstacles)
    assert meta["observation"]["names"] == list(obs_names(effector, obstacles))
    assert path.stat().st_size < 1_000_000
    a = pol(np.zeros((4, pol.obs_dim)))
    assert a.shape == (4, 2) and np.all(np.abs(a) <= 1.0)


@pytest.mark.parametrize("args, says", [
    (["--effector", "gripper"], "--effector must be one of fingertip, hand"),
    (["--init", "nowhere.pt"], "--init: checkpoint not found: nowhere.pt"),
    (["--max-dist", "0.02"], "--max-dist must exceed 0.05 m"),
    (["--open-x-max", "0.8"], "--open-x-max must lie in (0.35, 0.72] m"),
    (["-o", "push.pt"], "-o must name an .npz file"),
    (["--wall-x", "0.9", "0.8"], "--wall-x must be LO HI with 0.6 <= LO <= HI <= 1.0 m"),
    (["--effector", "panda", "--see-reach"], "--see-reach and --wall-x train on a floating effector"),
    (["--effector", "panda", "--max-dist", "0.4"], "the panda trains on the suites' push steps"),
])
def test_train_push_bad_options_exit_2_in_one_line(args, says, tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from extretarget.cli import app

    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(app, ["train-push", *args])
    assert res.exit_code == 2 and says in res.output and "Traceback" not in res.output, res.output
    assert list(tmp_path.iterdir()) == []          # nothing written (the default -o is policies/push.npz)
