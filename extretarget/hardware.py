"""Facts of the Franka arm and hand that several modules use, each defined once with its source.

Datasheet: Franka Emika "Panda / Franka Hand" product datasheet (hand stroke 80 mm, continuous
grasping force 70 N). Authors' code: /work/shared/reference/official-code-notes.md (the paper's
Isaac Gym controllers, `vec_task.py`).
"""

from __future__ import annotations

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

#: m, half thickness of the closed fingers' thin side, along the hand x axis: the Panda finger
#: collision hull is 1.05 cm there at its base (`contacts.antipodal.FINGER_FRONT` keeps the exact
#: hull value), rounded up to 1.1 cm; the shipped push policies were trained with this value as
#: their fingertip's radius, so it is fixed by them.
FINGER_HALF_THICKNESS = 0.011

#: Joint impedance stiffness of joint-space moves in sim, Nm/rad: the authors' sim gains kp_sim
#: (600, 600, 600, 600, 250, 150, 150).
JOINT_STIFFNESS = np.array([600.0] * 4 + [250.0, 150.0, 150.0])

#: Cartesian stiffness of free motion (N/m translational, Nm/rad rotational): this project's
#: value since the sim backend (af0b04a), a real stiffness (the force pressed is K times the
#: commanded offset). The authors' OSC gains (300, 30) are accelerations, not comparable.
CARTESIAN_STIFFNESS = np.array([1500.0] * 3 + [60.0] * 3)

#: Nm/rad, the posture (null-space) stiffness: the authors' kp_null = 10.
POSTURE_STIFFNESS = 10.0
