"""Learned push with obstacles (issue 6): obstacle tasks, the obstacle in the env and the observation."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pybullet as pb
import pytest

from extretarget import geometry
from extretarget.formats import Scene
from extretarget.formats.models import Obstacle
from extretarget.learn.env import OBSTACLE_SIZES, PushEnv, PushTask, heldout_tasks, sample_object, training_scene
from extretarget.primitives.push_observation import (OBS_DIM, OBSTACLE_OBS_NAMES, OBSTACLE_RANGE, Observer, obs_dim,
                                                     obs_layout, obs_names, planar, surface_distance)


def _gap(obj, X, ob: Obstacle) -> float:
    """Distance between the object at X and the obstacle, by sampling the obstacle's outline (no
    shared code with the env's coal query)."""
    c, yaw, half = np.asarray(ob.xy), math.radians(ob.yaw_deg), 0.5 * np.asarray(ob.size[:2])
    u = np.linspace(-1.0, 1.0, 81)
    outline = np.concatenate([np.column_stack([u * half[0], np.full_like(u, s * half[1])]) for s in (-1, 1)] +
                             [np.column_stack([np.full_like(u, s * half[0]), u * half[1]]) for s in (-1, 1)])
    R = geometry.yaw_rotation(yaw)[:2, :2]
    pts_W = outline @ R.T + c
    p, y = planar(X)
    pts_O = (pts_W - p) @ geometry.yaw_rotation(y)[:2, :2]
    return min(surface_distance(q, 0.5 * obj.extents[:2]) for q in pts_O)


def test_obstacle_tasks_are_the_heldout_tasks_with_an_obstacle_beside_the_path():
    plain, tasks = heldout_tasks(80), heldout_tasks(80, obstacles=True)
    assert all(np.allclose(a.X_goal.homogeneous, b.X_goal.homogeneous) and
               np.allclose(a.X_start.homogeneous, b.X_start.homogeneous) for a, b in zip(plain, tasks))
    assert not any(t.obstacles for t in plain)
    with_ob = [t for t in tasks if t.obstacles]
    assert 0.4 <= len(with_ob) / len(tasks) <= 0.75
    wall = training_scene().wall
    for t in with_ob:
        ob = t.obstacles[0]
        assert tuple(ob.size) in OBSTACLE_SIZES
        # Room for the fingers at start and goal (3 cm, less the outline sampling's error).
        assert _gap(t.obj, t.X_start, ob) >= 0.029 and _gap(t.obj, t.X_goal, ob) >= 0.029
        # Not off to the side: within 6 cm of the straight line start -> goal somewhere.
        p_s, p_g = planar(t.X_start)[0], planar(t.X_goal)[0]
        line = [pin.SE3(t.X_start.rotation, np.append(p_s + u * (p_g - p_s), t.X_start.translation[2]))
                for u in np.linspace(0, 1, 21)]
        assert min(_gap(t.obj, X, ob) for X in line) < 0.06 + 0.5 * np.linalg.norm(t.obj.extents[:2])
        X_B = ob.X_WB
        corners = X_B.translation[:2] + np.array([[sx, sy] for sx in (-1, 1) for sy in (-1, 1)]) * \
            (0.5 * np.asarray(ob.size[:2])) @ X_B.rotation[:2, :2].T
        assert np.all((corners - wall.p_WF[:2]) @ wall.normal_W[:2] >= 0.0)
        p_tip_B = X_B.rotation[:2, :2].T @ (t.p_tip - X_B.translation[:2])
        assert surface_distance(p_tip_B, 0.5 * np.asarray(ob.size[:2])) > 0.02


def test_obstacle_observation_is_the_nearest_obstacle_in_the_goal_frame():
    obj = sample_object(None, "cracker", randomise=False)
    G = pin.SE3(geometry.yaw_rotation(0.5 * math.pi), np.array([0.6, 0.0, 0.03]))
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03]))
    near = Obstacle(size=[0.2, 0.1, 0.1], xy=[0.45, 0.25], yaw_deg=30.0)
    far = Obstacle(size=[0.2, 0.1, 0.1], xy=[0.45, -0.6], yaw_deg=0.0)
    tip = np.array([0.45, 0.14])
    o = Observer(G, obj, None, obstacles=[far, near])(X, tip, np.zeros(2))
    assert o.shape == (obs_dim("fingertip", True),) == (OBS_DIM + len(OBSTACLE_OBS_NAMES),)
    flag, x, y, s2, c2, hx, hy, tip_d = o[OBS_DIM:]
    # The goal frame is turned a quarter turn: world (dx, dy) = (-0.15, 0.25) is (0.25, 0.15) in it.
    assert flag == 1.0 and np.allclose([x, y], [0.25, 0.15], atol=1e-6)
    assert np.allclose([s2, c2], [math.sin(2 * math.radians(30 - 90)), math.cos(2 * math.radians(30 - 90))], atol=1e-6)
    assert np.allclose([hx, hy], [0.1, 0.05])
    assert tip_d == pytest.approx(surface_distance(geometry.yaw_rotation(math.radians(30))[:2, :2].T
                                                   @ (tip - near.xy), np.array([0.1, 0.05])) - 0.011, abs=1e-6)
    # Nothing within OBSTACLE_RANGE (or no obstacles at all): reported absent, the same way.
    absent = Observer(G, obj, None, obstacles=[far])(X, tip, np.zeros(2))[OBS_DIM:]
    assert np.array_equal(absent, Observer(G, obj, None, obstacles=[])(X, tip, np.zeros(2))[OBS_DIM:])
    assert absent[0] == 0.0 and absent[-1] == pytest.approx(OBSTACLE_RANGE)
    # The other inputs are those of a policy without obstacles.
    assert np.array_equal(o[:OBS_DIM], Observer(G, obj, None)(X, tip, np.zeros(2)))


def test_obs_layout_names_each_policy_kind():
    assert obs_layout(obs_dim("fingertip")) == (False, False, False)
    assert obs_layout(obs_dim("hand")) == (True, False, False)
    assert obs_layout(obs_dim("fingertip", True)) == (False, True, False)
    assert obs_layout(obs_dim("hand", True)) == (True, True, False)
    assert obs_names("hand", True)[-len(OBSTACLE_OBS_NAMES):] == OBSTACLE_OBS_NAMES
    with pytest.raises(ValueError, match="no observation layout"):
        obs_layout(5)


@pytest.fixture(scope="module")
def obstacle_env():
    e = PushEnv(seed=5, obstacles=True)
    yield e
    e.close()


def test_env_places_the_tasks_obstacle_and_it_stops_the_fingertip(obstacle_env):
    env = obstacle_env
    obj = sample_object(None, "cracker", randomise=False)
    X = pin.SE3(np.eye(3), np.array([0.45, 0.15, 0.5 * obj.extents[2]]))
    G = pin.SE3(np.eye(3), np.array([0.55, 0.15, 0.5 * obj.extents[2]]))
    ob = Obstacle(size=list(OBSTACLE_SIZES[3]), xy=[0.45, -0.15], yaw_deg=0.0)
    task = PushTask(obj, X, G, False, np.array([0.45, 0.0]), obstacles=(ob,))
    obs = env.reset(task)
    assert obs.shape == (obs_dim("fingertip", True),) and obs[OBS_DIM] == 1.0
    body = env._active[0]
    p, _ = pb.getBasePositionAndOrientation(body, physicsClientId=env.client)
    assert np.allclose(p, [0.45, -0.15, 0.05], atol=1e-6)
    # Driven into it (-y, in the goal frame the same), the fingertip stops at the obstacle's face.
    for _ in range(20):
        env.step(np.array([0.0, -1.0]))
    face = -0.15 + 0.5 * OBSTACLE_SIZES[3][1]
    assert env.tip_xy()[1] == pytest.approx(face + 0.011, abs=0.004)
    # The next task without an obstacle parks it again.
    env.reset(PushTask(obj, X, G, False, np.array([0.45, 0.0])))
    assert env._active == []
    p, _ = pb.getBasePositionAndOrientation(body, physicsClientId=env.client)
    assert p[0] > 5.0


def test_plain_env_rejects_obstacle_tasks_and_a_blind_policy_sees_none():
    task = next(t for t in heldout_tasks(20, obstacles=True) if t.obstacles)
    plain = PushEnv(seed=0)
    try:
        with pytest.raises(ValueError, match="obstacles=True"):
            plain.reset(task)
    finally:
        plain.close()
    blind = PushEnv(seed=0, obstacles=True, observe_obstacles=False)
    try:
        assert blind.reset(task).shape == (OBS_DIM,)
    finally:
        blind.close()



def test_arm_policy_with_obstacle_inputs_sees_the_scenes_obstacles():
    from extretarget.backends.sim import SimBackend
    from extretarget.formats import GoalBall
    from extretarget.execute import Executor
    from extretarget.primitives.push_learned import ArmPusher
    from extretarget.primitives.base import Task

    scene = Scene.model_validate({"name": "t", "wall": {"x": 0.75}, "object": "cracker",
                                  "initial_pose": {"xyz": [0.45, 0.1, 0.03], "rpy_deg": [0, 0, 0]},
                                  "obstacles": [{"size": [0.2, 0.2, 0.1], "xy": [0.45, -0.2]}]})
    goal = GoalBall(xyz=[0.55, 0.1, 0.03], rpy_deg=[0, 0, 0], pos_tol=0.02, rot_tol_deg=14.0)
    with SimBackend(scene) as b:
        ex = Executor(b)
        arm = ArmPusher(ex.io, Task(goal=goal, scene=scene, time_limit=5.0), obs_dim("fingertip", True))
        ex.drive(arm.start())
        obs = arm.observe(b.observe_object(), np.zeros(2))
        assert obs.shape == (obs_dim("fingertip", True),) and obs[OBS_DIM] == 1.0
        assert np.allclose(obs[OBS_DIM + 1:OBS_DIM + 3], [-0.1, -0.3], atol=1e-6)     # goal frame = world here
        ex = Executor(b)
        blind = ArmPusher(ex.io, Task(goal=goal, scene=scene, time_limit=5.0), OBS_DIM)
        ex.drive(blind.start())
        assert blind.observe(b.observe_object(), np.zeros(2)).shape == (OBS_DIM,)
