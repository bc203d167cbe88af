name: place-test
description: Occluded grasping then placing (push-pivot-grasp-place), test scene; the wall and start of scenes/grasping_test.yaml. No goal, so the task goal is the last demo pose remapped and retargeted onto the ground (FORMATS.md).
wall: {x: 0.775, yaw_deg: -8.5}
object: cracker
initial_pose: {xyz: [0.45, -0.10, 0.03], rpy_deg: [0, 0, 100]}
