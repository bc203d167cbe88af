"""The shipped push policy on the simulated Panda, behind the push primitive's interface."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from extretarget.evaluate.learned_push import panda_tasks, panda_trial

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
    from extretarget.primitives.push_policy import PolicyError
    from extretarget.primitives.push_learned import LearnedPushPolicy

    with pytest.raises(PolicyError, match="not found"):
        LearnedPushPolicy(tmp_path / "none.npz")


def test_panda_env_runs_the_learned_push_on_the_arm():
    """The Panda training env (the gymnasium env behind the trainer's reset(task) / step): the
    hand's observation after the controller's own approach; episodes end within the step limit."""
    pytest.importorskip("gymnasium")
    from extretarget.learn.env import EPISODE_STEPS
    from extretarget.primitives.push_observation import obs_dim
    from extretarget.learn.rollout import make_env

    env = make_env("panda", seed=0)
    try:
        obs = env.reset(0)
        assert obs.shape == (obs_dim("panda"),) == (obs_dim("hand"),) and np.all(np.isfinite(obs))
        # After the approach the TCP is down beside the object, 4 cm off its outline (obs 13).
        assert 0.0 < obs[13] < 0.06
        X0 = env.env.backend.object_pose()
        for k in range(EPISODE_STEPS):
            obs, r, term, trunc, info = env.step(np.zeros(2))
            assert np.isfinite(r) and not term
        assert trunc and not info["success"] and env.t == EPISODE_STEPS
        # Standing still moved nothing: the arm holds its place under impedance.
        assert np.linalg.norm(env.env.backend.object_pose().translation - X0.translation) < 0.005
        assert env.reset(0).tolist() == env.reset(0).tolist()   # a task is an episode seed
    finally:
        env.close()


def test_trials_run_the_policy_they_are_given(tmp_path):
    from extretarget.execute import run_trial
    from extretarget.primitives.push_policy import PolicyError

    root = Path(__file__).resolve().parents[1]
    with pytest.raises(PolicyError, match="none.npz"):
        run_trial(root / "demos/grasping.yaml", root / "scenes/grasping_test.yaml", push="learned",
                  push_policy=tmp_path / "none.npz")


def _arm_scene(xy, yaw_deg: float, obj: str = "seasoning"):
    from extretarget.formats import Scene

    return Scene.model_validate({"name": "t", "wall": {"x": 0.75}, "object": obj,
                                 "initial_pose": {"xyz": [xy[0], xy[1], 0.025], "rpy_deg": [0, 0, yaw_deg]}})


def test_approach_next_to_the_wall_keeps_the_hand_body_off_it():
    """The object 2 cm from the wall, its goal away from it: the side behind the object is the wall's,
    where the hand body (20 cm long) would land on the wall's top; the approach comes down clear of
    the wall with the fingers at the pushing height."""
    import numpy as np

    from extretarget.backends.sim import SimBackend
    from extretarget.formats import GoalBall
    from extretarget.primitives.push_observation import OBS_DIM
    from extretarget.execute import Executor
    from extretarget.primitives.push_learned import ArmPusher
    from extretarget.primitives.base import Task

    scene = _arm_scene((0.636, -0.087), -23.5)
    goal = GoalBall(xyz=[0.41, -0.16, 0.025], rpy_deg=[0, 0, -32.0], pos_tol=0.02, rot_tol_deg=14.0)
    with SimBackend(scene) as b:
        ex = Executor(b)
        arm = ArmPusher(ex.io, Task(goal=goal, scene=scene, time_limit=5.0), OBS_DIM)
        ex.drive(arm.start())
        assert not b.robot_touches(b.fixtures[0])
        assert abs(b.robot_state().X_WE.translation[2] - arm.z) < 0.01
        # Stopping leaves no lead: the velocity target is put back on the TCP (a fresh command
        # would otherwise carry it on to the leash).
        for _ in range(3):
            ex.drive(arm.command(np.array([0.0, 1.0])))
        tcp = arm.tcp_xy()
        ex.drive(arm.command(np.zeros(2)))
        assert np.allclose(arm.target[:2], tcp, atol=1e-9)


def test_approach_out_near_the_reach_from_up_high_keeps_the_elbow_bent():
    """Avoidance's second push: the object out at 0.67 m, the arm up high where the last push left
    it. The approach goes out from over the object (its posture there), not from up high, where
    the elbow straightened to its limit and the TCP stalled past the reach."""
    from extretarget.backends.sim import SimBackend
    from extretarget.formats import GoalBall
    from extretarget.primitives.push_observation import REACH
    from extretarget.execute import Executor
    from extretarget.primitives.push_learned import ArmPusher
    from extretarget.primitives.base import Task, ik_posture
    from extretarget.retarget.robot_ik import RobotIK

    from extretarget.formats import Scene

    scene = Scene.model_validate({"name": "t", "wall": {"x": 0.80}, "object": "cracker",
                                  "initial_pose": {"xyz": [0.617, 0.249, 0.03], "rpy_deg": [0, 0, 22.0]}})
    goal = GoalBall(xyz=[0.628, -0.094, 0.03], rpy_deg=[0, 0, 15.0], pos_tol=0.02, rot_tol_deg=15.0)
    with SimBackend(scene) as b:
        assert b.robot_state().X_WE.translation[2] > 0.4          # from up high
        ex = Executor(b)
        arm = ArmPusher(ex.io, Task(goal=goal, scene=scene, time_limit=5.0, posture_at=ik_posture(RobotIK(scene))), 23)
        ex.drive(arm.start())
        s = b.robot_state()
        assert s.q[3] < -0.3, s.q                                  # joint 4's limit is -0.07
        assert np.linalg.norm(s.X_WE.translation[:2]) <= REACH + 0.01
        assert abs(s.X_WE.translation[2] - arm.z) < 0.01


def test_squeeze_in_between_the_object_and_a_wall_close_behind_it():
    """Cereal with its far face 5 cm from the wall: the 4 cm start behind it is blocked (the hand's
    hulls would press the wall), a start nearer the face has the hand between object and wall,
    clear of both; 3.2 cm from the wall the hand body does not fit above the fingers (its hull
    would press the wall 3 mm at the nearest start: the box model this replaced let it graze) and
    there is none; 10 cm off the 4 cm start is clear."""
    from extretarget.formats import Scene
    import pinocchio as pin

    from extretarget.primitives.hand_clearance import HandClearance
    from extretarget.primitives.push_learned import _comes_down_clear, _hand_options, _squeeze_in, push_height

    d = np.array([1.0, 0.0])                                   # from the object toward the wall

    def case(free):
        scene = Scene.model_validate({"name": "t", "wall": {"x": 0.75}, "object": "cereal",
                                      "initial_pose": {"xyz": [0.75 - free - 0.095, 0.0, 0.035],
                                                       "rpy_deg": [0, 0, 180.0]}})
        face = np.array([0.75 - free, 0.0])
        return HandClearance(scene), face, push_height(scene.object, scene)

    clear, face, z = case(0.05)
    assert not any(_comes_down_clear(face + 0.04 * d, R, z, clear) for R in _hand_options(-d))
    pre, R = _squeeze_in(face, d, _hand_options(-d), z, clear)
    assert 0.011 < (pre - face) @ d < 0.05 - 0.011
    assert clear.distance(pin.SE3(R, np.append(pre, z))) > 0.0       # the real hand clear of the wall
    clear, face, z = case(0.032)
    assert _squeeze_in(face, d, _hand_options(-d), z, clear) is None
    clear, face, z = case(0.10)
    assert any(_comes_down_clear(face + 0.04 * d, R, z, clear) for R in _hand_options(-d))


def test_learned_push_brings_an_object_out_from_close_to_the_wall():
    """A validation goal (seed 110000, #39) the learned push failed before squeezing in: cereal 3 cm
    from the wall, its goal 26 cm toward the base. From the sides it was pushed along the wall."""
    name, task = panda_tasks(seed=110000)[39]
    assert name == "cereal" and not task.at_wall
    r = panda_trial(name, task, "learned", 39)
    assert r.success, r.reason


def test_goal_stop_only_where_the_far_side_of_the_goal_is_out_of_reach():
    """Avoidance's first push (out to 9 cm off the wall, near the reach) stops where the TCP touches
    the object in G_i; a goal whose far side is within reach, a push from farther out (its second
    push) and a goal flush at the wall keep the arm's reach."""
    import pinocchio as pin

    from extretarget.formats import GoalBall, Scene
    from extretarget.primitives.push_observation import FINGER_RADIUS
    from extretarget.primitives.push_learned import ARM_REACH, goal_stop_reach

    scene = Scene.model_validate({"name": "t", "wall": {"x": 0.80}, "object": "cracker",
                                  "initial_pose": {"xyz": [0.31, 0.24, 0.03], "rpy_deg": [0, 0, 0]}})
    half = 0.5 * scene.object.extents[:2]

    def at(x, y):
        return pin.SE3(np.eye(3), np.array([x, y, 0.03]))

    def goal(x, y):
        return GoalBall(xyz=[x, y, 0.03], rpy_deg=[0, 0, 0], pos_tol=0.02, rot_tol_deg=15.0)

    r = float(np.hypot(0.637, 0.256))
    u = np.array([0.637, 0.256]) / r
    stop = goal_stop_reach(at(0.31, 0.24), goal(0.637, 0.256), scene)
    assert stop == pytest.approx(r - float(np.abs(half) @ np.abs(u)) - FINGER_RADIUS + 0.01)
    assert stop < ARM_REACH - 0.05
    assert goal_stop_reach(at(0.31, 0.24), goal(0.45, 0.0), scene) == ARM_REACH
    assert goal_stop_reach(at(0.62, 0.25), goal(0.628, -0.094), scene) == ARM_REACH
    flush = 0.80 - half[0] - 0.005
    assert goal_stop_reach(at(0.45, 0.0), goal(flush, 0.0), scene) == ARM_REACH


def test_aim_short_only_where_an_overshoot_would_leave_the_far_side_out_of_reach():
    """Avoidance's second push (along the wall, 9 cm off it) aims 3 cm short of G_i toward the
    base, keeping G_i's orientation; a goal well inside the reach, one flush at the wall, one off a
    nearer wall (which would stop the overshoot itself) and no shortfall aim at G_i itself."""
    from extretarget.formats import GoalBall, Scene
    from extretarget.primitives.push_learned import aim_short, push_back_blocked

    scene = Scene.model_validate({"name": "t", "wall": {"x": 0.80}, "object": "cracker",
                                  "initial_pose": {"xyz": [0.31, 0.24, 0.03], "rpy_deg": [0, 0, 0]}})

    def goal(x, y, yaw_deg=20.0):
        return GoalBall(xyz=[x, y, 0.03], rpy_deg=[0, 0, yaw_deg], pos_tol=0.02, rot_tol_deg=15.0)

    g = goal(0.628, -0.094)
    X = aim_short(g, scene, 0.03)
    p_g = g.X.translation
    assert X.translation == pytest.approx(p_g - 0.03 * np.append(p_g[:2] / np.linalg.norm(p_g[:2]), 0.0))
    assert X.rotation == pytest.approx(g.X.rotation)
    assert aim_short(g, scene, 0.0).isApprox(g.X)
    inside = goal(0.45, 0.0)
    assert aim_short(inside, scene, 0.03).isApprox(inside.X)
    flush = goal(0.80 - 0.5 * float(scene.object.extents[0]) - 0.005, 0.0, yaw_deg=0.0)
    assert aim_short(flush, scene, 0.03).isApprox(flush.X)
    # Off a nearer wall, within reach: the wall would stop the overshoot, no aiming short.
    near = Scene.model_validate({**scene.model_dump(mode="json"), "wall": {"x": 0.72}})
    g = goal(0.55, 0.0, yaw_deg=0.0)
    assert push_back_blocked(g.X, np.array([1.0, 0.0]), near, 0.03, 0.04)
    assert not push_back_blocked(g.X, np.array([1.0, 0.0]), near, 0.03, 0.04, fixtures=False)
    assert aim_short(g, near, 0.03).isApprox(g.X)


def test_aim_short_along_a_wall_away_from_an_obstacle_corner():
    """Storage's first goal, flush against the wall with an obstacle 7 cm along it: the policy aims
    3 cm along the wall away from the obstacle (an overshoot into that corner cannot be pushed
    back); without the obstacle both sides are free and it aims at G_i."""
    from extretarget.formats import GoalBall, Scene
    from extretarget.primitives.push_learned import aim_short, push_back_blocked

    spec = {"name": "t", "wall": {"x": 0.75}, "object": "cereal",
            "obstacles": [{"name": "o", "size": [0.185, 0.235, 0.14], "xy": [0.53, 0.26]}],
            "initial_pose": {"xyz": [0.42, -0.04, 0.035], "rpy_deg": [0, 0, 85]}}
    scene = Scene.model_validate(spec)
    g = GoalBall(xyz=[0.615, -0.027, 0.035], rpy_deg=[0, 0, 90], pos_tol=0.02, rot_tol_deg=15.0)
    assert scene.wall_clearance(g.X) < 0.02
    assert push_back_blocked(g.X, np.array([0.0, 1.0]), scene, 0.03, 0.04)
    assert not push_back_blocked(g.X, np.array([0.0, -1.0]), scene, 0.03, 0.04)
    assert aim_short(g, scene, 0.03).translation == pytest.approx(g.X.translation - [0.0, 0.03, 0.0])
    free = Scene.model_validate({**spec, "obstacles": []})
    assert aim_short(g, free, 0.03).isApprox(g.X)


def test_a_push_without_progress_restarts_from_where_the_object_is(tmp_path):
    """A policy that never moves stalls: after `stall_s` without progress the controller starts the
    policy again (up off the object, down behind it), until the time limit, and says how often."""
    import numpy as np

    from extretarget.backends.sim import SimBackend
    from extretarget.formats import GoalBall
    from extretarget.primitives.push_policy import PushNetwork
    from extretarget.execute import Executor
    from extretarget.primitives.push_learned import LearnedPushPolicy
    from extretarget.primitives.base import Task

    still = PushNetwork.load(SHIPPED)
    still = PushNetwork({f"W{i}": np.zeros_like(W) for i, W in enumerate(still.W)} |
                   {f"b{i}": np.zeros_like(b) for i, b in enumerate(still.b)}, still.mean, 1.0 / still.inv_std ** 2)
    assert np.array_equal(still(np.zeros(still.obs_dim)), np.zeros(2))
    scene = _arm_scene((0.45, 0.0), 0.0)
    goal = GoalBall(xyz=[0.6, 0.0, 0.025], rpy_deg=[0, 0, 0], pos_tol=0.02, rot_tol_deg=14.0)
    with SimBackend(scene) as b:
        out = Executor(b).run(LearnedPushPolicy(still, stall_s=2.0), Task(goal=goal, scene=scene, time_limit=12.0))
    assert not out.succeeded and "did not reach G_i" in out.reason
    assert 2 <= out.detail["restarts"] <= 5
    with SimBackend(scene) as b:
        out = Executor(b).run(LearnedPushPolicy(still, stall_s=None), Task(goal=goal, scene=scene, time_limit=6.0))
    assert out.detail["restarts"] == 0


def test_a_restart_with_the_object_unmoved_starts_from_another_side():
    """Starting again from the same place repeats the same push: with the object where the last
    start left it the next start is the next candidate around it; once the object has moved the
    first candidate (behind it, away from the goal) again."""
    import numpy as np
    import pinocchio as pin

    from extretarget.backends.sim import SimBackend
    from extretarget.formats import GoalBall
    from extretarget.primitives.push_observation import OBS_DIM
    from extretarget.execute import Executor
    from extretarget.primitives.push_learned import ArmPusher
    from extretarget.primitives.base import Task

    scene = _arm_scene((0.45, 0.0), 0.0)
    goal = GoalBall(xyz=[0.6, 0.0, 0.025], rpy_deg=[0, 0, 0], pos_tol=0.02, rot_tol_deg=14.0)
    with SimBackend(scene) as b:
        ex = Executor(b)
        arm = ArmPusher(ex.io, Task(goal=goal, scene=scene, time_limit=5.0), OBS_DIM)
        ex.drive(arm.start())
        first = arm.tcp_xy()
        assert first[0] < 0.45 - 0.05                  # behind the object, away from the goal
        ex.drive(arm.restart())
        second = arm.tcp_xy()
        assert arm.turn == 1 and np.linalg.norm(second - first) > 0.03
        X = b.object_pose()
        b.set_object_pose(pin.SE3(X.rotation, X.translation + np.array([0.03, 0.0, 0.0])))
        ex.drive(arm.restart())
        assert arm.turn == 0 and np.linalg.norm(arm.tcp_xy() - (first + [0.03, 0.0])) < 0.01


def test_commands_outward_stop_at_the_arms_reach():
    """The arm's workspace ends at ARM_REACH (past it the arm snapped back and swept the table): a
    policy commanding outward moves the TCP out to ARM_REACH and no farther."""
    import numpy as np

    from extretarget.backends.sim import SimBackend
    from extretarget.formats import GoalBall
    from extretarget.primitives.push_observation import OBS_DIM
    from extretarget.execute import Executor
    from extretarget.primitives.push_learned import ARM_REACH, ArmPusher
    from extretarget.primitives.base import Task

    scene = _arm_scene((0.45, 0.0), 0.0)
    goal = GoalBall(xyz=[0.45, 0.15, 0.025], rpy_deg=[0, 0, 0], pos_tol=0.02, rot_tol_deg=14.0)
    with SimBackend(scene) as b:
        ex = Executor(b)
        arm = ArmPusher(ex.io, Task(goal=goal, scene=scene, time_limit=5.0), OBS_DIM)
        ex.drive(arm.start())
        assert arm.tcp_xy()[1] < -0.1                  # behind the object, away from the goal
        a = arm.observer.R_g.T @ np.array([0.0, -1.0])  # on, away from the object (goal frame)
        for _ in range(50):
            ex.drive(arm.command(a))
        r = float(np.linalg.norm(arm.tcp_xy()))
        assert ARM_REACH - 0.03 < r < ARM_REACH + 0.01


def test_sub_goal_leads_along_the_line_to_the_goal():
    import math

    import numpy as np
    import pinocchio as pin

    from extretarget import geometry
    from extretarget.primitives.push_learned import sub_goal

    def X(x, y, yaw):
        return pin.SE3(geometry.yaw_rotation(yaw), np.array([x, y, 0.03]))

    S, G = X(0.3, 0.0, 0.0), X(0.6, 0.0, 0.4)
    # 10 cm on from the object's projection onto S-G (2 cm off the line), turned a third of the way.
    g = sub_goal(X(0.35, 0.02, 0.0), S, G, 0.10)
    assert np.allclose(g.translation[:2], [0.45, 0.0]) and g.translation[2] == G.translation[2]
    assert math.atan2(g.rotation[1, 0], g.rotation[0, 0]) == pytest.approx(0.2)
    assert sub_goal(X(0.52, 0.01, 0.0), S, G, 0.10) is G          # within 10 cm: G itself
    assert sub_goal(X(0.7, 0.0, 0.0), S, G, 0.10) is G            # past it: G itself
