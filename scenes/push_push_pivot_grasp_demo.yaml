name: push-push-pivot-grasp-demo
description: >
  Push-push-pivot-grasp (issue 28, a composition beyond Table I), demo scene: the object starts
  beside a low obstacle (the paper's obstacle 1, 25.8 x 30.8 x 7.7 cm); a first push carries it
  forward past the obstacle, a second slides it across behind the obstacle flush onto the wall,
  then it is pivoted upright against the wall and grasped. The object's short side faces the
  wall (yaw 0): its depth from the wall is then the box's shortest horizontal extent, which leaves
  the second push room between the obstacle and the wall for the largest standard object.
wall: {x: 0.75, yaw_deg: 0}
obstacles:
  - {name: obstacle1, size: [0.258, 0.308, 0.077], xy: [0.33, -0.06]}
object: cracker
initial_pose: {xyz: [0.30, 0.25, 0.03], rpy_deg: [0, 0, 0]}
goal: {kind: lifted, height: 0.05}
