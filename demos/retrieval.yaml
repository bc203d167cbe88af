# Keyframe demo: the object pose at t = 0, at each contact switch and at the end.
name: retrieval
scene: ../scenes/retrieval_demo.yaml
primitives: [pull, push, pivot, grasp]
switch_times: [4.0, 8.0, 12.0]
trajectory:
  t: [0.0, 4.0, 8.0, 12.0, 15.0]
  xyz:
  - [0.42, -0.35, 0.03]
  - [0.42, -0.08, 0.03]
  - [0.671, -0.05, 0.03]
  - [0.72, -0.05, 0.079]
  - [0.7, -0.05, 0.179]
  quat_xyzw:
  - [0.0, 0.0, 0.0, 1.0]
  - [0.0, 0.0, 0.0, 1.0]
  - [0.0, 0.0, 0.0, 1.0]
  - [0.0, 0.707107, 0.0, 0.707107]
  - [0.0, 0.707107, 0.0, 0.707107]
source: {kind: handwritten, notes: 'pull out of the gap between obstacles 2 and 3, push to the wall, pivot,
    grasp'}
