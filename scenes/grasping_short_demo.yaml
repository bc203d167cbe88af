name: grasping-short-demo
description: Occluded grasping of short objects (paper Table II, push-pivot-pull-grasp), demo scene on cracker with the wall at 80 cm.
wall: {x: 0.80, yaw_deg: 0}
object: cracker
initial_pose: {xyz: [0.45, 0.03, 0.03], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
