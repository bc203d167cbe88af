"""The Panda model: frames, limits, kinematics and distances checked against PyBullet and coal."""

import numpy as np
import pinocchio as pin
import pybullet as pb
import pytest

from extretarget.formats import Scene
from extretarget.robot import FINGERTIP_Z_F, PAD_Z_F, WIDTH_MAX, pin_q, robot_model

CRACKER = [0.158, 0.21, 0.06]


def make_scene(wall_x=0.75, wall_yaw_deg=0.0, box=CRACKER, obstacles=()):
    return Scene(name="t", wall=dict(x=wall_x, yaw_deg=wall_yaw_deg),
                 obstacles=[dict(size=list(s), xy=list(xy)) for s, xy in obstacles],
                 object=dict(name="box", box=list(box), mass=0.4),
                 initial_pose=dict(xyz=[0.45, 0.0, box[2] / 2], quat_xyzw=[0, 0, 0, 1]))


@pytest.fixture(scope="module")
def bullet_robot():
    cid = pb.connect(pb.DIRECT)
    rob = pb.loadURDF(str(robot_model("panda").urdf), useFixedBase=True, physicsClientId=cid)
    names = {pb.getJointInfo(rob, j, physicsClientId=cid)[12].decode(): j
             for j in range(pb.getNumJoints(rob, physicsClientId=cid))}
    yield cid, rob, names
    pb.disconnect(cid)


def set_bullet_q(cid, rob, names, x):
    q = pin_q(x)
    joints = [f"panda_link{i}" for i in range(1, 8)] + ["panda_leftfinger", "panda_rightfinger"]
    for name, v in zip(joints, q):
        pb.resetJointState(rob, names[name], v, physicsClientId=cid)


def random_x(rng):
    p = robot_model("panda")
    return rng.uniform(p.lower, p.upper)


def test_model_loaded_once_with_urdf_limits_and_convex_hulls():
    p = robot_model("panda")
    assert robot_model("panda") is p
    assert p.model.nq == 9
    np.testing.assert_allclose(p.lower[:7], [-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671])
    np.testing.assert_allclose(p.upper[:7], [2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671])
    assert (p.lower[7], p.upper[7]) == (0.0, WIDTH_MAX)
    assert all(type(go.geometry).__name__.startswith("Convex") for go in p.geom.geometryObjects)


def test_tcp_and_pad_frames():
    p = robot_model("panda")
    data = p.model.createData()
    x = np.r_[0.1, -0.3, 0.2, -2.0, 0.1, 1.8, 0.5, 0.06]
    pin.framesForwardKinematics(p.model, data, pin_q(x))
    X_WH = data.oMf[p.hand]
    np.testing.assert_allclose(X_WH.actInv(data.oMf[p.tcp].translation), [0, 0, 0.105], atol=1e-12)
    # pads: 0.0584 (finger joint) + 0.045 along the hand z, +-width/2 along the closing axis
    np.testing.assert_allclose(X_WH.actInv(data.oMf[p.left_pad].translation), [0, 0.03, 0.1034], atol=1e-12)
    np.testing.assert_allclose(X_WH.actInv(data.oMf[p.right_pad].translation), [0, -0.03, 0.1034], atol=1e-12)
    assert FINGERTIP_Z_F - PAD_Z_F == pytest.approx(0.0088)


def test_forward_kinematics_matches_pybullet(bullet_robot):
    cid, rob, names = bullet_robot
    p = robot_model("panda")
    data = p.model.createData()
    rng = np.random.default_rng(0)
    for _ in range(5):
        x = random_x(rng)
        pin.framesForwardKinematics(p.model, data, pin_q(x))
        set_bullet_q(cid, rob, names, x)
        for link, frame in (("panda_grasptarget", p.tcp), ("panda_hand", p.hand)):
            s = pb.getLinkState(rob, names[link], computeForwardKinematics=True, physicsClientId=cid)
            np.testing.assert_allclose(s[4], data.oMf[frame].translation, atol=1e-6)
            R = np.array(pb.getMatrixFromQuaternion(s[5])).reshape(3, 3)
            np.testing.assert_allclose(R, data.oMf[frame].rotation, atol=1e-6)


def test_frame_jacobian_matches_finite_differences():
    w = make_scene().robot_world()
    rng = np.random.default_rng(1)
    x = random_x(rng)
    w.update(x)
    p0, J = w.position(w.robot.left_pad).copy(), w.frame_jacobian(w.robot.left_pad)
    h = 1e-6
    for i in range(8):
        e = np.zeros(8)
        e[i] = h
        w.update(x + e)
        np.testing.assert_allclose((w.position(w.robot.left_pad) - p0) / h, J[:3, i], atol=1e-5)


def test_distance_gradients_match_finite_differences():
    sc = make_scene()
    w = sc.robot_world()
    w.set_object_pose(pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03])))
    x = np.r_[0.0, 0.5, 0.0, -2.0, 0.0, 2.5, 0.785, 0.04]
    w.update(x)
    near = np.argsort(w.distances)[:6]
    for k in near:
        g = w.distance_gradient(int(k))
        fd = np.zeros(8)
        h = 1e-4
        for i in range(8):
            e = np.zeros(8)
            e[i] = h
            w.update(x + e)
            a = w.distances[k]
            w.update(x - e)
            fd[i] = (a - w.distances[k]) / (2 * h)
        w.update(x)
        np.testing.assert_allclose(g, fd, atol=2e-4, err_msg=w.pair_names[k])


def test_world_pairs_and_signed_penetration():
    sc = make_scene(obstacles=[((0.2, 0.2, 0.1), (0.3, 0.4))])
    w = sc.robot_world()
    names = " ".join(w.pair_names)
    for body in ("ground", "wall", "obstacle0", "object"):
        assert body in names
    assert "panda_hand_0-panda_link0_0" in names or "panda_link0_0-panda_hand_0" in names
    x = np.r_[sc.robot.home_q, 0.04]
    w.update(x)
    # the object box sunk 20 mm around the left pad: both fingers penetrate, distances negative
    p = w.position(w.robot.left_pad).copy()
    w.set_object_pose(pin.SE3(np.eye(3), p - np.array([0, 0, 0.02])))
    w.update(x)
    assert w.distances[w.left_finger_pair] < -0.01
    # the same box far away: positive and equal to the gap computed by hand (box top to fingertip)
    w.set_object_pose(pin.SE3(np.eye(3), np.array([p[0], p[1], 0.03])))
    w.update(x)
    tip_z = p[2] - (FINGERTIP_Z_F - PAD_Z_F)
    assert w.distances[w.left_finger_pair] == pytest.approx(tip_z - 0.06, abs=5e-4)
