name: grasping-demo-salt
description: Occluded grasping demo (push-pivot-grasp) on salt, to be retargeted onto cracker (paper Table II).
wall: {x: 0.75, yaw_deg: 0}
object: salt
initial_pose: {xyz: [0.42, 0.02, 0.045], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
