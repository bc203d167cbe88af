# Table I's tasks on robot-sim (franky-sim's MuJoCo FR3, a second physics engine, driven through
# `--backend franka` and judged on MuJoCo's true pose), on scenes nobody tuned on: the scene
# families of generalization.yaml for the five Table I tasks (the same ranges, suite seed, cell
# names and splits, so a trial draws the scene that suite's trial of the same index draws), nominal
# (robot-sim models no perturbation), 7 standard objects x 2 drawn scenes per task = 70 trials.
# A robot-sim trial starts its own MuJoCo subprocess and takes minutes: one at a time by default.
#   extretarget report run scenes/suites/robot_sim_heldout.yaml --backend robot-sim --out docs/results/robot_sim_heldout
#   extretarget report run scenes/suites/robot_sim_heldout.yaml --backend robot-sim --split tuning --out out/robot_sim_tuning
# Tune on the tuning split only; the README reports the held-out split.
name: robot_sim_heldout
description: Table I's scene families on robot-sim (MuJoCo, --backend franka), nominal, held-out seeds
seed: 17                        # generalization.yaml's: the same trial seeds, hence the same drawn scenes
trials: 2                       # drawn scenes per object and task
splits:
  tuning: [0, 1000]
  held_out: [9000, 10000]       # for reporting: 1000-8999, studied once reported, are spent
start_jitter: [0.0, 0.0]        # the families draw the start

families:                       # copied from generalization.yaml (tests/test_robot_sim_suite.py checks)
  avoidance:
    wall_dx: 0.03
    wall_dyaw_deg: 5
    obstacle_dx: 0.02
    obstacle_dy: 0.02
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12
  storage:
    wall_dx: 0.02
    wall_dyaw_deg: 3
    obstacle_dx: 0.01
    obstacle_dy: 0.01
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12
    goal_with: wall
  grasping_pivot:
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
  retrieval:
    wall_dx: 0.02
    wall_dyaw_deg: 3
    obstacle_dx: 0.01
    obstacle_dy: 0.01
    start_dx: 0.015
    start_dy: 0.015
    start_dyaw_deg: 5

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

tables:
  - name: nominal
    title: "Scene families on robot-sim (MuJoCo, --backend franka), nominal, judged on the true pose"
    cells: [avoidance, storage, grasping_pivot, grasping, retrieval]
