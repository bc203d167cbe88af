name: grasping-demo-coffee
description: Occluded grasping demo (push-pivot-grasp) on coffee, to be retargeted onto cracker (paper Table II).
wall: {x: 0.75, yaw_deg: 0}
object: coffee
initial_pose: {xyz: [0.42, 0.02, 0.0475], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
