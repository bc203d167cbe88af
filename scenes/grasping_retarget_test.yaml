name: grasping-retarget-test
description: Retargeting grasping demos from other objects onto cracker (paper Table II), test wall at 77.5 cm, +8.5 deg.
wall: {x: 0.775, yaw_deg: 8.5}
object: cracker
initial_pose: {xyz: [0.45, 0.08, 0.03], rpy_deg: [0, 0, 85]}
goal: {kind: lifted, height: 0.05}
