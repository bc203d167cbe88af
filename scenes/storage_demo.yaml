name: storage-demo
description: >
  Object storage (paper Table I, push-pivot-pull), demo scene: push the object to the wall, pivot
  it upright against the wall, pull it along the wall into the slot between the wall and
  obstacle 2 (18.5 x 23.5 x 14 cm).
wall: {x: 0.80, yaw_deg: 0}
obstacles:
  - {name: obstacle2, size: [0.185, 0.235, 0.140], xy: [0.53, 0.26]}
object: cracker
initial_pose: {xyz: [0.42, -0.02, 0.03], rpy_deg: [0, 0, 90]}
goal: {kind: region, min: [0.6225, 0.17, 0.0], max: [0.80, 0.40, 0.30]}
