name: push-push-pivot-grasp-demo
description: >
  Push-push-pivot-grasp (issue 28, a composition beyond Table I), demo scene: the object starts
  beside a low obstacle (the paper's obstacle 1, 25.8 x 30.8 x 7.7 cm); a first push carries it
  forward past the obstacle, a second slides it across behind the obstacle flush onto the wall,
  then it is pivoted upright against the wall and grasped.
wall: {x: 0.75, yaw_deg: 0}
obstacles:
  - {name: obstacle1, size: [0.258, 0.308, 0.077], xy: [0.33, -0.06]}
object: cracker
initial_pose: {xyz: [0.30, 0.24, 0.03], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
