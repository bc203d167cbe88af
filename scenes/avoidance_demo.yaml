name: avoidance-demo
description: >
  Obstacle avoidance (paper Table I, push-push), demo scene. The object starts beside a low
  obstacle; a first push carries it forward past the obstacle, a second push slides it sideways
  behind it. Obstacle 1 of the paper (25.8 x 30.8 x 7.7 cm), placed for a Panda at the origin.
wall: {x: 0.80, yaw_deg: 0}
obstacles:
  - {name: obstacle1, size: [0.258, 0.308, 0.077], xy: [0.36, -0.06]}
object: cracker
initial_pose: {xyz: [0.30, 0.23, 0.03], rpy_deg: [0, 0, 0]}
goal: {kind: pose, xyz: [0.63, -0.10, 0.03], yaw_deg: 0, pos_tol: 0.03, rot_tol_deg: 15}
