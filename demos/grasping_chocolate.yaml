# Keyframe demo: the object pose at t = 0, at each contact switch and at the end.
name: grasping_chocolate
scene: ../scenes/grasping_demo_chocolate.yaml
primitives: [push, pivot, grasp]
switch_times: [4.0, 8.0]
trajectory:
  t: [0.0, 4.0, 8.0, 11.0]
  xyz:
  - [0.42, 0.02, 0.0425]
  - [0.65, 0.0, 0.0425]
  - [0.7075, 0.0, 0.1]
  - [0.6875, 0.0, 0.2]
  quat_xyzw:
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.5, 0.5, 0.5, 0.5]
  - [0.5, 0.5, 0.5, 0.5]
source: {kind: handwritten, notes: grasping demonstrated on chocolate}
