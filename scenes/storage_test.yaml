name: storage-test
description: Object storage (paper Table I, push-pivot-pull), test scene with the wall at 75 cm.
wall: {x: 0.75, yaw_deg: 0}
obstacles:
  - {name: obstacle2, size: [0.185, 0.235, 0.140], xy: [0.53, 0.26]}
object: cracker
initial_pose: {xyz: [0.42, -0.04, 0.03], rpy_deg: [0, 0, 85]}
goal: {kind: region, min: [0.6225, 0.17, 0.0], max: [0.75, 0.40, 0.30]}
