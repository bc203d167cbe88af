# The paper suite's Table I cells (scenes/suites/paper.yaml, the same seed and cell names, so the
# same trial seeds) with the demos tracked from rendered videos (demos/, see README.md).
name: paper_from_video
description: the paper suite's Table I cells with the five demos tracked from rendered videos (same seeds
  as docs/results/paper)
seed: 0
trials: 5
pose_noise:
- 0.0
- 0.0
start_jitter:
- 0.02
- 10.0
cells:
- name: avoidance
  label: Avoidance
  demo: demos/avoidance.yaml
  scene: ../../../scenes/avoidance_test.yaml
  objects:
  - cracker
  - cereal
  - cocoa
  - flapjack
  - oat
  - seasoning
  - wafer
  paper: avoidance
- name: storage
  label: Storage
  demo: demos/storage.yaml
  scene: ../../../scenes/storage_test.yaml
  objects:
  - cracker
  - cereal
  - cocoa
  - flapjack
  - oat
  - seasoning
  - wafer
  paper: storage
- name: grasping_pivot
  label: Grasping, by the wall
  demo: demos/grasping_pivot.yaml
  scene: ../../../scenes/grasping_pivot_test.yaml
  objects:
  - cracker
  - cereal
  - cocoa
  - flapjack
  - oat
  - seasoning
  - wafer
  paper: grasping_pivot
- name: grasping
  label: Grasping
  demo: demos/grasping.yaml
  scene: ../../../scenes/grasping_test.yaml
  objects:
  - cracker
  - cereal
  - cocoa
  - flapjack
  - oat
  - seasoning
  - wafer
  paper: grasping
- name: retrieval
  label: Retrieval
  demo: demos/retrieval.yaml
  scene: ../../../scenes/retrieval_test.yaml
  objects:
  - cracker
  - cereal
  - cocoa
  - flapjack
  - oat
  - seasoning
  - wafer
  paper: retrieval
- name: grasping_ablation
  label: Grasping, no retarget_x
  demo: demos/grasping.yaml
  scene: ../../../scenes/grasping_test.yaml
  objects:
  - cracker
  - cereal
  - cocoa
  - flapjack
  - oat
  - seasoning
  - wafer
  retarget_x: false
  paper: grasping_ablation
tables:
- name: table1
  title: Table I from video demos
  cells:
  - avoidance
  - storage
  - grasping_pivot
  - grasping
  - retrieval
  - grasping_ablation
