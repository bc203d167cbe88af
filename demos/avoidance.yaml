# Keyframe demo: the object pose at t = 0, at each contact switch and at the end.
name: avoidance
scene: ../scenes/avoidance_demo.yaml
primitives: [push, push]
switch_times: [4.0]
trajectory:
  t: [0.0, 4.0, 8.0]
  xyz:
  - [0.3, 0.23, 0.03]
  - [0.63, 0.21, 0.03]
  - [0.63, -0.1, 0.03]
  quat_xyzw:
  - [0.0, 0.0, 0.0, 1.0]
  - [0.0, 0.0, 0.0, 1.0]
  - [0.0, 0.0, 0.0, 1.0]
source: {kind: handwritten, notes: 'push forward past obstacle 1, then sideways behind it'}
