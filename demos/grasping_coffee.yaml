# Keyframe demo: the object pose at t = 0, at each contact switch and at the end.
name: grasping_coffee
scene: ../scenes/grasping_demo_coffee.yaml
primitives: [push, pivot, grasp]
switch_times: [4.0, 8.0]
trajectory:
  t: [0.0, 4.0, 8.0, 11.0]
  xyz:
  - [0.42, 0.02, 0.0475]
  - [0.67, 0.0, 0.0475]
  - [0.7025, 0.0, 0.08]
  - [0.6825, 0.0, 0.18]
  quat_xyzw:
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.5, 0.5, 0.5, 0.5]
  - [0.5, 0.5, 0.5, 0.5]
source: {kind: handwritten, notes: grasping demonstrated on coffee}
