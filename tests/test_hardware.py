"""One hand, one set of constants: the hardware facts are defined once (extretarget/hardware.py and
the robot model's collision hulls), the values match the hulls, and the designed push, the learned
push and the franka backend use those same objects."""

import numpy as np
import pinocchio as pin
import pytest

from extretarget import hardware
from extretarget.formats import GoalBall, Scene
from extretarget.primitives.base import Task
from extretarget.primitives.hand_clearance import HandClearance
from extretarget.primitives.policy import ObjectObservation, Observation
from extretarget.robot import robot_model


def _scene(model: str = "panda") -> Scene:
    return Scene.model_validate({"name": "t", "object": "cracker", "robot": {"model": model},
                                 "wall": {"x": 0.75}, "obstacles": [{"size": [0.1, 0.1, 0.1], "xy": [0.4, 0.3]}],
                                 "initial_pose": {"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]}})


def _hull_points(clear: HandClearance, link: str) -> np.ndarray:
    return np.vstack([np.asarray(shape.points()) @ X.rotation.T + X.translation
                      for name, shape, X in clear.parts if name == link])


def test_hand_constants_are_the_panda_hulls():
    clear = HandClearance(_scene("panda"))
    finger = _hull_points(clear, "leftfinger")
    assert np.max(np.abs(finger[:, 0])) == pytest.approx(hardware.FINGER_HULL_HALF_THICKNESS, abs=2e-4)
    assert hardware.FINGER_HALF_THICKNESS >= hardware.FINGER_HULL_HALF_THICKNESS      # rounded up
    hand = _hull_points(clear, "hand")          # TCP frame: z along the approach, the hand above at z < 0
    assert -np.max(hand[:, 2]) == pytest.approx(hardware.HAND_UNDERSIDE_ABOVE_TCP, abs=5e-4)


def _observation(scene: Scene) -> Observation:
    from extretarget.backends.base import RobotState

    X_WE = pin.SE3(pin.utils.rpyToMatrix(np.pi, 0.0, 0.0), np.array([0.45, 0.0, 0.3]))
    robot = RobotState(np.asarray(scene.robot.home_q, dtype=float), np.zeros(7), 0.0, X_WE, np.zeros(6))
    return Observation(0.0, 1 / 60, robot=robot, object=ObjectObservation(scene.initial_pose.X),
                       forces={"object": 0.0, "env": 0.0})


def _shapes(clear: HandClearance) -> set[int]:
    return {id(shape) for _, shape, _ in clear.parts}


def test_both_pushes_and_the_franka_backend_share_the_hand_and_the_constants():
    from extretarget.backends import franka
    from extretarget.primitives import push, push_learned, push_observation
    from extretarget.primitives.policy import PolicyIO

    scene = _scene()
    model_shapes = {id(g.geometry) for g in robot_model(scene.robot.model).geom.geometryObjects}
    task = Task(goal=GoalBall(xyz=[0.6, 0.0, 0.03], quat_xyzw=[0, 0, 0, 1]), scene=scene)
    designed = push.PushPolicy()
    designed.reset(task, _observation(scene))
    designed.act(_observation(scene))                     # its first tick builds its clearance check
    learned = push_learned.ArmPusher(PolicyIO(_observation(scene)), task, push_observation.OBS_DIM)
    for clear in (designed._clear, learned.clear):
        assert isinstance(clear, HandClearance) and _shapes(clear) <= model_shapes
    # the franka backend's TCP comes from the same robot model (its kinematics' model object)
    assert franka.ArmKinematics(scene.robot.model).robot is robot_model(scene.robot.model)
    # the stiffness and grip-force objects are hardware's own
    assert franka.CARTESIAN_STIFFNESS is hardware.CARTESIAN_STIFFNESS
    assert franka.POSTURE_STIFFNESS is hardware.POSTURE_STIFFNESS
    assert franka.FrankaBackend.command_gripper.__defaults__ == (hardware.GRIP_FORCE,)
    assert push.PushPolicy().stiffness == push_learned.LearnedPushPolicy.stiffness == hardware.CARTESIAN_STIFFNESS[0]
    assert push_learned.ARM_REACH is hardware.ARM_REACH and push_observation.REACH is hardware.TRAINING_REACH
    assert push_observation.FINGER_RADIUS is hardware.FINGER_HALF_THICKNESS
    assert push_observation.HAND_CLEARANCE is hardware.HAND_UNDERSIDE_ABOVE_TCP
