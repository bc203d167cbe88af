name: place-demo
description: Occluded grasping then placing (push-pivot-grasp-place), demo scene; the wall and start of scenes/grasping_demo.yaml.
wall: {x: 0.75, yaw_deg: 0}
object: cracker
initial_pose: {xyz: [0.42, 0.02, 0.03], rpy_deg: [0, 0, 90]}
