name: avoidance-test
description: Obstacle avoidance (paper Table I, push-push), test scene; wall and obstacle as in the demo.
wall: {x: 0.80, yaw_deg: 0}
obstacles:
  - {name: obstacle1, size: [0.258, 0.308, 0.077], xy: [0.36, -0.06]}
object: cracker
initial_pose: {xyz: [0.31, 0.24, 0.03], rpy_deg: [0, 0, 8]}
