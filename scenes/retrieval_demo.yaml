name: retrieval-demo
description: >
  Object retrieval (paper Table I, pull-push-pivot-grasp), demo scene: the object lies in the gap
  between obstacle 2 (18.5 x 23.5 x 14 cm) and obstacle 3 (21 x 25.5 x 16.3 cm), too narrow to
  push it out from the side; pull it out from the top, push it to the wall, pivot, grasp.
wall: {x: 0.75, yaw_deg: 0}
obstacles:
  - {name: obstacle2, size: [0.185, 0.235, 0.140], xy: [0.22, -0.35]}
  - {name: obstacle3, size: [0.210, 0.255, 0.163], xy: [0.635, -0.35]}
object: cracker
initial_pose: {xyz: [0.42, -0.35, 0.03], rpy_deg: [0, 0, 0]}
goal: {kind: lifted, height: 0.05}
