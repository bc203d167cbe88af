name: push-pivot-test
description: Push-pivot (issue 28), test scene with the wall at 77.5 cm, -8.5 deg (as in the grasping test).
wall: {x: 0.775, yaw_deg: -8.5}
object: cracker
initial_pose: {xyz: [0.45, -0.10, 0.03], rpy_deg: [0, 0, 100]}
