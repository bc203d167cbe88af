# Issue 6: Table I's tasks with pushes, the learned push against the designed one on the same
# trials (a learned cell draws its designed cell's seeds: the same placements of the object). Run:
#   extretarget report run scenes/suites/learned_push.yaml --workers 2 --out out/learned_push
# Paths are relative to this file. A learned cell runs the shipped policies/push.npz unless it
# names another (push_policy: ../../docs/experiments/push_policy/push_obstacles.npz); the policy's bytes are part of
# each trial's key, so a retrained policy reruns its trials.
name: learned_push
description: Table I tasks with pushes (avoidance, storage, push-pivot-grasp, retrieval), learned vs designed push
seed: 0
trials: 5                       # per object and cell, as the paper suite
pose_noise: [0.0, 0.0]
start_jitter: [0.02, 10.0]

cells:
  - {name: avoidance_learned, label: "Avoidance, learned", demo: ../../demos/avoidance.yaml,
     scene: ../avoidance_test.yaml, objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer],
     push: learned, paper: avoidance, seeds: avoidance_designed}
  - {name: avoidance_designed, label: "Avoidance, designed", demo: ../../demos/avoidance.yaml,
     scene: ../avoidance_test.yaml, objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer],
     paper: avoidance}
  - {name: storage_learned, label: "Storage, learned", demo: ../../demos/storage.yaml,
     scene: ../storage_test.yaml, objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer],
     push: learned, paper: storage, seeds: storage_designed}
  - {name: storage_designed, label: "Storage, designed", demo: ../../demos/storage.yaml,
     scene: ../storage_test.yaml, objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer],
     paper: storage}
  - {name: grasping_learned, label: "Grasping, learned", demo: ../../demos/grasping.yaml,
     scene: ../grasping_test.yaml, objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer],
     push: learned, paper: grasping, seeds: grasping_designed}
  - {name: grasping_designed, label: "Grasping, designed", demo: ../../demos/grasping.yaml,
     scene: ../grasping_test.yaml, objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer],
     paper: grasping}
  - {name: retrieval_learned, label: "Retrieval, learned", demo: ../../demos/retrieval.yaml,
     scene: ../retrieval_test.yaml, objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer],
     push: learned, paper: retrieval, seeds: retrieval_designed}
  - {name: retrieval_designed, label: "Retrieval, designed", demo: ../../demos/retrieval.yaml,
     scene: ../retrieval_test.yaml, objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer],
     paper: retrieval}

comparisons:
  - {name: avoidance, title: "Avoidance: learned against designed push (Fisher's exact test)", a: avoidance_designed, b: avoidance_learned}
  - {name: storage, title: "Storage: learned against designed push", a: storage_designed, b: storage_learned}
  - {name: grasping, title: "Grasping: learned against designed push", a: grasping_designed, b: grasping_learned}
  - {name: retrieval, title: "Retrieval: learned against designed push", a: retrieval_designed, b: retrieval_learned}
