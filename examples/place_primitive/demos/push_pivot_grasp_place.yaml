# Hand-written, keyframe-only (FORMATS.md): the samples at t = 0, at every switch time and at the
# end. The first four are demos/grasping.yaml's poses at its start, its two switches and its end
# (pushed to the wall, pivoted onto its side, lifted 10 cm); the place segment then carries the
# object 20 cm back from the wall and 20 cm along it and sets it down standing as it was held.
name: push-pivot-grasp-place
scene: ../scenes/place_demo.yaml
primitives: [push, pivot, grasp, place]
switch_times: [4.4062, 7.8562, 10.9333]
trajectory:
  t: [0.0, 4.4062, 7.8562, 10.9333, 16.0]
  xyz:
  - [0.42, 0.02, 0.02999]
  - [0.644488, 0.020027, 0.029989]
  - [0.719478, 0.020032, 0.104989]
  - [0.719482, 0.020029, 0.204988]
  - [0.519482, 0.220029, 0.104989]
  quat_xyzw:
  - [-0.000001, 0.0, 0.707107, 0.707107]
  - [-0.000007, -0.000004, 0.70703, 0.707183]
  - [0.500022, 0.500009, 0.499976, 0.499993]
  - [0.500006, 0.500022, 0.499989, 0.499983]
  - [0.500006, 0.500022, 0.499989, 0.499983]
source:
  kind: handwritten
  notes: demos/grasping.yaml's keyframes plus a place segment written by hand
