# Keyframe demo: the object pose at t = 0, at each contact switch and at the end.
name: grasping
scene: ../scenes/grasping_demo.yaml
primitives: [push, pivot, grasp]
switch_times: [4.0, 8.0]
trajectory:
  t: [0.0, 4.0, 8.0, 11.0]
  xyz:
  - [0.42, 0.02, 0.03]
  - [0.645, 0.0, 0.03]
  - [0.72, 0.0, 0.105]
  - [0.7, 0.0, 0.205]
  quat_xyzw:
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.5, 0.5, 0.5, 0.5]
  - [0.5, 0.5, 0.5, 0.5]
source: {kind: handwritten, notes: 'push to the wall, pivot upright, grasp'}
