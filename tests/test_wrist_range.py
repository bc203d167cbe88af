"""The planner and the push keep joint 7 (the wrist) inside its range: on robot-sim an FR3 posture
at 0.032 rad from joint 7's limit was refused by the fence, and nearest-turn hand yaws alone wind
the wrist over a long push."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from extretarget.formats import load_scene
from extretarget.hardware import PLAN_JOINT_MARGIN
from extretarget.primitives.base import hand_down, nearest_hand_yaw
from extretarget.retarget.robot_ik import RobotIK
from extretarget.robot import operating_limits, robot_model

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name", ["panda", "fr3"])
def test_turning_the_hand_about_its_z_turns_joint_7_by_as_much(name):
    # nearest_hand_yaw predicts joint 7 from the turn's z component: check that against the model
    p = robot_model(name)
    d = p.model.createData()
    q = pin.neutral(p.model)
    q[:7] = [0.1, -0.4, 0.05, -2.1, 0.0, 1.7, 0.3]
    pin.framesForwardKinematics(p.model, d, q)
    R0 = d.oMf[p.tcp].rotation.copy()
    q[6] += 0.4
    pin.framesForwardKinematics(p.model, d, q)
    assert pin.log3(R0.T @ d.oMf[p.tcp].rotation) == pytest.approx([0.0, 0.0, 0.4], abs=1e-9)


def test_the_hand_turns_the_long_way_rather_than_past_joint_7s_limit():
    lo, hi = operating_limits("fr3")
    R_now = hand_down(np.array([1.0, 0.0]))
    R_target = hand_down(np.array([np.cos(0.5), np.sin(0.5)]))     # 0.5 rad one way, 2.64 the other
    nearest = nearest_hand_yaw(R_target, R_now)
    assert np.allclose(nearest, R_target)
    # the nearer turn changes joint 7 by -0.5 or +0.5 rad (the hand's z points down): with the wrist
    # 0.3 rad from whichever limit that turn approaches, the other turn is taken
    dq7 = pin.log3(R_now.T @ R_target)[2]
    q7 = (hi[6] - 0.3) if dq7 > 0 else (lo[6] + 0.3)
    chosen = nearest_hand_yaw(R_target, R_now, q7, (lo[6], hi[6]))
    assert np.allclose(chosen, R_target @ np.diag([-1.0, -1.0, 1.0]))
    assert lo[6] <= q7 + pin.log3(R_now.T @ chosen)[2] <= hi[6]
    # with room, the nearer turn as before
    assert np.allclose(nearest_hand_yaw(R_target, R_now, 0.0, (lo[6], hi[6])), R_target)


def test_retarget_q_keeps_the_margin_inside_the_urdf_limits():
    p = robot_model("fr3")
    lo, hi = operating_limits("fr3")
    assert np.allclose(lo[:7], p.lower[:7] + PLAN_JOINT_MARGIN) and np.allclose(hi[:7], p.upper[:7] - PLAN_JOINT_MARGIN)
    assert lo[7] == p.lower[7] and hi[7] == p.upper[7]          # the width keeps its full range
    scene = load_scene(ROOT / "scenes" / "grasping_test.yaml")
    ik = RobotIK(scene)
    lo, hi = operating_limits(scene.robot.model)
    assert np.allclose(ik.world.lower, lo) and np.allclose(ik.world.upper, hi)    # the IK's bounds
    # seeded with joint 7 at its URDF limit, the 'top' configuration still ends inside the margin
    p = robot_model(scene.robot.model)
    r = ik.solve("top", scene.initial_pose.X, q_seed=np.r_[ik.home[:6], p.upper[6]])
    assert r.success
    assert np.all(r.q[:7] >= lo[:7] - 1e-9) and np.all(r.q[:7] <= hi[:7] + 1e-9)
