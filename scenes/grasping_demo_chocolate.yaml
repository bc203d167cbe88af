name: grasping-demo-chocolate
description: Occluded grasping demo (push-pivot-grasp) on chocolate, to be retargeted onto cracker (paper Table II).
wall: {x: 0.75, yaw_deg: 0}
object: chocolate
initial_pose: {xyz: [0.42, 0.02, 0.0425], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
