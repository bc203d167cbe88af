name: grasping-demo
description: Occluded grasping (paper Table I, push-pivot-grasp), demo scene.
wall: {x: 0.75, yaw_deg: 0}
object: cracker
initial_pose: {xyz: [0.42, 0.02, 0.03], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
