name: retrieval-test
description: Object retrieval (paper Table I, pull-push-pivot-grasp), test scene with the wall at 80 cm and the obstacles moved.
wall: {x: 0.80, yaw_deg: 0}
obstacles:
  - {name: obstacle2, size: [0.185, 0.235, 0.140], xy: [0.22, -0.40]}
  - {name: obstacle3, size: [0.210, 0.255, 0.163], xy: [0.635, -0.373]}
object: cracker
initial_pose: {xyz: [0.42, -0.385, 0.03], rpy_deg: [0, 0, 0]}
goal: {kind: lifted, height: 0.05}
