# Keyframe demo: the object pose at t = 0, at each contact switch and at the end.
name: storage
scene: ../scenes/storage_demo.yaml
primitives: [push, pivot, pull]
switch_times: [4.0, 8.0]
trajectory:
  t: [0.0, 4.0, 8.0, 12.0]
  xyz:
  - [0.42, -0.02, 0.03]
  - [0.695, 0.0, 0.03]
  - [0.77, 0.0, 0.105]
  - [0.77, 0.27, 0.105]
  quat_xyzw:
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.0, 0.0, 0.707107, 0.707107]
  - [0.5, 0.5, 0.5, 0.5]
  - [0.5, 0.5, 0.5, 0.5]
source: {kind: handwritten, notes: 'push to the wall, pivot, pull into the slot behind obstacle 2'}
