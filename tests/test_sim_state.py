"""The sim backend's proprioception: built once per state read, fresh after every step, and the
kinematics of the joint states PyBullet reports."""

import numpy as np
import pinocchio as pin
import pybullet as pb

from extretarget.backends.control import ArmDynamics
from extretarget.backends.sim import ALL_JOINTS, SimBackend
from extretarget.formats import load_scene

from conftest import SCENES


def test_robot_state_is_the_last_read():
    with SimBackend(load_scene(SCENES / "grasping_test.yaml"), visuals=False) as b:
        X0 = b.robot_state().X_WE
        b.command_cartesian(pin.SE3(X0.rotation, X0.translation + np.array([0.05, 0.0, -0.05])))
        dyn = ArmDynamics()
        for _ in range(20):
            b.step()
            s = b.robot_state()
            assert b.robot_state() is s                      # once per read
            states = pb.getJointStates(b.robot, ALL_JOINTS, physicsClientId=b.client)
            q9 = np.array([j[0] for j in states])
            dq9 = np.array([j[1] for j in states])
            np.testing.assert_array_equal(s.q, q9[:7])
            np.testing.assert_array_equal(s.dq, dq9[:7])
            assert s.width == q9[7] + q9[8]
            dyn.update(q9, dq9)
            np.testing.assert_allclose(s.X_WE.homogeneous, dyn.tcp_pose().homogeneous, atol=1e-12)
            np.testing.assert_allclose(s.v_WE, dyn.tcp_velocity(), atol=1e-12)
        assert np.linalg.norm(s.X_WE.translation - X0.translation) > 0.01   # it moved: not a stale state
