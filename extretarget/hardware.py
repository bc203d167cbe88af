"""Facts of the Franka arm and hand that several modules use, each defined once with its source.

Datasheet: Franka Emika "Panda / Franka Hand" product datasheet (hand stroke 80 mm, continuous
grasping force 70 N). Authors' code: /work/shared/reference/official-code-notes.md (the paper's
Isaac Gym controllers, `vec_task.py`).
"""

from __future__ import annotations

import math

import numpy as np

#: rad, how far inside each arm joint's URDF limits retarget_q keeps its configurations: robot.yaml's
#: fence refuses a joint target within `safety.joint_margin` (default 0.05 rad) of a limit, and a
#: tracked joint passes its target by a little; an FR3 posture at 0.032 rad from joint 7's limit was
#: refused on robot-sim (avoidance, cereal, 07a0c94).
PLAN_JOINT_MARGIN = 0.07

#: m, the hand's full opening: the datasheet's 80 mm stroke (each URDF finger joint 0..0.04 m; the
#: authors' gripper action is the total gap in [0, 0.08] m).
MAX_WIDTH = 0.08

#: N, the force the gripper closes with by default: this project's choice (grasp and pivot), inside
#: the datasheet's 70 N continuous grasping force.
GRIP_FORCE = 40.0

#: m, the Panda finger collision hull's half width along the hand x axis at its base (the closed
#: fingers' thin side): the antipodal contact keeps the pads this far plus 2 mm off the object.
#: tests/test_hardware.py checks it against the robot model's hulls.
FINGER_HULL_HALF_THICKNESS = 0.0105

#: m, FINGER_HULL_HALF_THICKNESS rounded up: the shipped push policies were trained with this
#: value as their fingertip's radius, so it is fixed by them.
FINGER_HALF_THICKNESS = 0.011

#: m from the TCP up to the hand body's underside (the hand hull, 10.5 cm TCP): how high the
#: fingers reach below anything the hand body passes over. tests/test_hardware.py checks it
#: against the robot model's hulls.
HAND_UNDERSIDE_ABOVE_TCP = 0.039

#: m from the robot's base axis: the TCP tracks a slow target at the push height out to 0.80-0.82 m
#: (bearings -30..30 deg, either hand yaw); pushing, with the target ahead, the arm snapped back at
#: 0.80 m: the learned push cuts its commands here.
ARM_REACH = 0.78


def in_reach(p_W, workspace=None) -> bool:
    """Whether a point (x, y or x, y, z in W) is inside ARM_REACH of the base axis and, given the
    robot's TCP fence `workspace` (robot.yaml `safety.workspace`: `min`, `max` in W), inside its box
    on the axes the point has: the fence refuses a target outside it and stops the robot."""
    if math.hypot(p_W[0], p_W[1]) > ARM_REACH:
        return False
    if workspace is None:
        return True
    return all(lo <= v <= hi for v, lo, hi in zip(p_W, workspace.min, workspace.max))


#: m, the more cautious reach of the learned push's training hand: 4 cm inside ARM_REACH, where the
#: elbow does not reach its limit.
TRAINING_REACH = ARM_REACH - 0.04

#: Joint impedance stiffness of joint-space moves in sim, Nm/rad: the authors' sim gains kp_sim
#: (600, 600, 600, 600, 250, 150, 150).
JOINT_STIFFNESS = np.array([600.0] * 4 + [250.0, 150.0, 150.0])

#: Cartesian stiffness of free motion (N/m translational, Nm/rad rotational): this project's
#: value since the sim backend (af0b04a), a real stiffness (the force pressed is K times the
#: commanded offset). The authors' OSC gains (300, 30) are accelerations, not comparable.
CARTESIAN_STIFFNESS = np.array([1500.0] * 3 + [60.0] * 3)


def cartesian_stiffness(translational: float = float(CARTESIAN_STIFFNESS[0]),
                        rotational: float = float(CARTESIAN_STIFFNESS[3])) -> np.ndarray:
    """A Cartesian stiffness (3 translational N/m, then 3 rotational Nm/rad): CARTESIAN_STIFFNESS
    with one or both parts changed (a primitive that presses harder, a stiffer turn)."""
    return np.array([translational] * 3 + [rotational] * 3)

#: m/s, the fastest a servo moves the TCP down to a target less than NEAR_GROUND above the ground:
#: the Cartesian impedance lags a fast line by about its speed times its time constant and overshoots
#: as much where the line stops (a 0.3 m/s descent to a push height of 3.5 cm lagged 3.3 cm, overshot
#: 3 cm and pressed a finger on the ground at 40 N); at this speed the overshoot stays under the
#: finger clearance of the lowest push height (1.3 cm).
DESCENT_SPEED = 0.1
NEAR_GROUND = 0.06

#: A descent beside a fixture (`base.descend`): within FIXTURE_MARGIN (m) of the wall or an obstacle,
#: by the scene's model of them, the hand comes down at FIXTURE_SPEED (m/s) and stops where it no
#: longer follows its line by BLOCKED_LAG (m; ~9 N at the Cartesian stiffness). The model's fixtures
#: may stand 2 cm off (twice the realistic wall error): the hand body came down 12 mm from a believed
#: wall at 0.14 m/s onto the true one, 1.9 cm nearer, at 145 N in one tick; so, it stopped on the
#: wall's top at 11 N (0.02 m/s) and 13 N (0.04 m/s).
FIXTURE_MARGIN = 0.03
FIXTURE_SPEED = 0.04
BLOCKED_LAG = 0.006
#: A turn of the hand about the vertical that takes it closer to a fixture within FIXTURE_MARGIN
#: (the pull's and the top drag's yaw correction) goes at FIXTURE_TURN (rad/s; the hand lags it by
#: ~0.3 deg) and stops where the hand no longer follows by BLOCKED_TURN (rad; ~1.4 Nm at the drag's
#: 80 Nm/rad, ~14 N at the hand's end): a turn sweeps the hand's 20 cm length, and one at 0.5 rad/s
#: pressed it on a wall 7 mm nearer than believed at 34 N.
FIXTURE_TURN = 0.05
BLOCKED_TURN = 0.0175

#: Nm/rad, the posture (null-space) stiffness: the authors' kp_null = 10.
POSTURE_STIFFNESS = 10.0
