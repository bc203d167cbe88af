name: push-push-pivot-grasp-test
description: Push-push-pivot-grasp (issue 28), test scene with the wall at 77 cm, -5 deg, the obstacle and the start moved.
wall: {x: 0.77, yaw_deg: -5}
obstacles:
  - {name: obstacle1, size: [0.258, 0.308, 0.077], xy: [0.34, -0.08]}
object: cracker
initial_pose: {xyz: [0.31, 0.25, 0.03], rpy_deg: [0, 0, 5]}
goal: {kind: lifted, height: 0.05}
