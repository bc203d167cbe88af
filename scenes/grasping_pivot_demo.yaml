name: grasping-pivot-demo
description: Occluded grasping without the push (paper Table I, pivot-grasp), demo scene; the object starts flush against the wall.
wall: {x: 0.75, yaw_deg: 0}
object: cracker
initial_pose: {xyz: [0.645, 0.0, 0.03], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
