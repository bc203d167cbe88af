# Keyframe demo: the object pose at t = 0, at each contact switch and at the end.
name: grasping_short
scene: ../scenes/grasping_short_demo.yaml
primitives: [push, pivot, pull, grasp]
switch_times: [4.0, 8.0, 11.0]
trajectory:
  t: [0.0, 4.0, 8.0, 11.0, 14.0]
  xyz:
  - [0.45, 0.03, 0.03]
  - [0.695, 0.0, 0.03]
  - [0.77, 0.0, 0.105]
  - [0.69, 0.0, 0.105]
  - [0.67, 0.0, 0.205]
  quat_xyzw:
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.5, 0.5, 0.5, 0.5]
  - [0.5, 0.5, 0.5, 0.5]
  - [0.5, 0.5, 0.5, 0.5]
source: {kind: handwritten, notes: 'push, pivot, pull away from the wall to make room for the fingers,
    grasp'}
