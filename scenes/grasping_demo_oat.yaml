name: grasping-demo-oat
description: Occluded grasping demo (push-pivot-grasp) on oat, to be retargeted onto cracker (paper Table II).
wall: {x: 0.75, yaw_deg: 0}
object: oat
initial_pose: {xyz: [0.42, 0.02, 0.0275], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
