# Transfer beyond the tuned scenes (issue 17): every trial draws its own test scene from ranges about
# the task's test scene (wall, obstacles, the object's start), seeded, and the realistic cells add
# model error (the world differs from the scene file the robot plans with). Each of the 7 standard
# objects x 10 drawn scenes per Table I task, the 3 short objects x 10.
#   extretarget report run scenes/suites/generalization.yaml --workers 2 --out out/gen        (held-out seeds)
#   extretarget report run scenes/suites/generalization.yaml --split tuning --out out/gen_tuning
# Tune on the tuning split only; the README reports the held-out split.
name: generalization
description: scene families per Table I task and short objects, nominal and under the realistic model error, held-out seeds
seed: 17
trials: 10                      # drawn scenes per object
splits:
  tuning: [0, 1000]             # trial indices (their seeds) for tuning
  held_out: [9000, 10000]       # for reporting: 1000-8999, studied once reported, are spent
start_jitter: [0.0, 0.0]        # the families draw the start

families:
  avoidance:
    wall_dx: 0.03
    wall_dyaw_deg: 5
    obstacle_dx: 0.02
    obstacle_dy: 0.02
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12
  storage:                      # the goal region lies between the obstacle and the wall
    wall_dx: 0.02
    wall_dyaw_deg: 3
    obstacle_dx: 0.01
    obstacle_dy: 0.01
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12
    goal_with: wall
  grasping_pivot:               # the start stays against the wall
    wall_dx: 0.03
    wall_dyaw_deg: 5
    start_dy: 0.03
    start_dyaw_deg: 5
  grasping:
    wall_dx: 0.03
    wall_dyaw_deg: 5
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12
  retrieval:                    # the object starts between two obstacles
    wall_dx: 0.02
    wall_dyaw_deg: 3
    obstacle_dx: 0.01
    obstacle_dy: 0.01
    start_dx: 0.015
    start_dy: 0.015
    start_dyaw_deg: 5
  grasping_short:
    wall_dx: 0.03
    wall_dyaw_deg: 5
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12

perturbations:
  realistic:                    # drawn per trial; each friction pair kind on its own
    friction: [0.7, 1.3]
    mass: [0.7, 1.3]
    size: 0.005                 # per box axis, m
    noise: [0.005, 2.0]         # tracker [m, deg]
    latency: [0.05, 0.05]       # s
    wall_dx: 0.01
    wall_dyaw_deg: 2

cells:
  - {name: avoidance, label: Avoidance, demo: ../../demos/avoidance.yaml, scene: ../avoidance_test.yaml,
     objects: ["class:standard"], family: avoidance}
  - {name: storage, label: Storage, demo: ../../demos/storage.yaml, scene: ../storage_test.yaml,
     objects: ["class:standard"], family: storage}
  - {name: grasping_pivot, label: "Grasping, by the wall", demo: ../../demos/grasping_pivot.yaml,
     scene: ../grasping_pivot_test.yaml, objects: ["class:standard"], family: grasping_pivot}
  - {name: grasping, label: Grasping, demo: ../../demos/grasping.yaml, scene: ../grasping_test.yaml,
     objects: ["class:standard"], family: grasping}
  - {name: retrieval, label: Retrieval, demo: ../../demos/retrieval.yaml, scene: ../retrieval_test.yaml,
     objects: ["class:standard"], family: retrieval}
  - {name: grasping_short, label: "Grasping, short objects", demo: ../../demos/grasping_short.yaml,
     scene: ../grasping_short_test.yaml, objects: ["class:short"], family: grasping_short}
  # The same drawn scenes (seeds) under the realistic model error.
  - {name: avoidance_realistic, label: "Avoidance, realistic", demo: ../../demos/avoidance.yaml,
     scene: ../avoidance_test.yaml, objects: ["class:standard"], family: avoidance, perturb: realistic,
     seeds: avoidance}
  - {name: storage_realistic, label: "Storage, realistic", demo: ../../demos/storage.yaml,
     scene: ../storage_test.yaml, objects: ["class:standard"], family: storage, perturb: realistic,
     seeds: storage}
  - {name: grasping_pivot_realistic, label: "Grasping by the wall, realistic", demo: ../../demos/grasping_pivot.yaml,
     scene: ../grasping_pivot_test.yaml, objects: ["class:standard"], family: grasping_pivot,
     perturb: realistic, seeds: grasping_pivot}
  - {name: grasping_realistic, label: "Grasping, realistic", demo: ../../demos/grasping.yaml,
     scene: ../grasping_test.yaml, objects: ["class:standard"], family: grasping, perturb: realistic,
     seeds: grasping}
  - {name: retrieval_realistic, label: "Retrieval, realistic", demo: ../../demos/retrieval.yaml,
     scene: ../retrieval_test.yaml, objects: ["class:standard"], family: retrieval, perturb: realistic,
     seeds: retrieval}
  - {name: grasping_short_realistic, label: "Short objects, realistic", demo: ../../demos/grasping_short.yaml,
     scene: ../grasping_short_test.yaml, objects: ["class:short"], family: grasping_short,
     perturb: realistic, seeds: grasping_short}

# Success against each single perturbation at three magnitudes (ranges drawn per trial), on the
# same drawn scenes as the nominal cells: 1 scene per object and level.
sweeps:
  - name: friction
    cells: &tasks [avoidance, storage, grasping_pivot, grasping, retrieval]
    labels: ["x[0.85,1.15]", "x[0.7,1.3]", "x[0.5,1.5]"]
    levels: [{friction: [0.85, 1.15]}, {friction: [0.7, 1.3]}, {friction: [0.5, 1.5]}]
  - name: mass
    cells: *tasks
    labels: ["x[0.85,1.15]", "x[0.7,1.3]", "x[0.5,1.5]"]
    levels: [{mass: [0.85, 1.15]}, {mass: [0.7, 1.3]}, {mass: [0.5, 1.5]}]
  - name: size
    cells: *tasks
    labels: ["±2.5 mm", "±5 mm", "±10 mm"]
    levels: [{size: 0.0025}, {size: 0.005}, {size: 0.01}]
  - name: noise
    cells: *tasks
    labels: ["2.5 mm/1°", "5 mm/2°", "10 mm/4°"]
    levels: [{noise: [0.0025, 1.0]}, {noise: [0.005, 2.0]}, {noise: [0.01, 4.0]}]
  - name: latency
    cells: *tasks
    labels: ["25 ms", "50 ms", "100 ms"]
    levels: [{latency: [0.025, 0.025]}, {latency: [0.05, 0.05]}, {latency: [0.1, 0.1]}]
  - name: wall
    cells: *tasks
    labels: ["±0.5 cm/±1°", "±1 cm/±2°", "±2 cm/±4°"]
    levels: [{wall_dx: 0.005, wall_dyaw_deg: 1}, {wall_dx: 0.01, wall_dyaw_deg: 2}, {wall_dx: 0.02, wall_dyaw_deg: 4}]

tables:
  - name: nominal
    title: "Scene families, nominal (the world is the scene file)"
    cells: [avoidance, storage, grasping_pivot, grasping, retrieval, grasping_short]
  - name: realistic
    title: "Scene families, realistic model error (drawn per trial)"
    cells: [avoidance_realistic, storage_realistic, grasping_pivot_realistic, grasping_realistic,
            retrieval_realistic, grasping_short_realistic]
failure_analysis: [avoidance, storage, grasping_pivot, grasping, retrieval, grasping_short]
