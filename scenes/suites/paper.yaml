# The paper's experiments (Wu et al. 2024, Sec. VI) in simulation, at the paper's sample sizes:
# 5 trials per object and cell. Run: extretarget report run scenes/suites/paper.yaml --workers 2
# Paths are relative to this file. `paper:` names the hardware counterpart in
# extretarget/report/paper.py (shown beside our numbers, never mixed with them).
name: paper
description: Tables I and II, the retarget_x ablation and the failure analysis of Sec. VI
seed: 0
trials: 5                       # per object and cell
# Perception noise [m, deg] of every cell (the sim backend's Gaussian pose-estimate noise). The
# paper does not report its hardware noise level, so none is assumed here; `report run --pose-noise
# 0.005,2` reruns the suite with noise.
pose_noise: [0.0, 0.0]
# Each trial places the object anew: up to 2 cm in x and y and 10 deg in yaw from the test scene's
# initial pose, drawn from the trial's seed (a start by the wall stays by the wall), as each of the
# paper's hardware trials started from a new placement (Table II: "5 different initial poses").
start_jitter: [0.02, 10.0]

cells:
  # ---- Table I: 7 standard objects x 5 trials per task (all demos on cracker)
  - name: avoidance
    label: Avoidance
    demo: ../../demos/avoidance.yaml
    scene: ../avoidance_test.yaml
    objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer]
    paper: avoidance
  - name: storage
    label: Storage
    demo: ../../demos/storage.yaml
    scene: ../storage_test.yaml
    objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer]
    paper: storage
  - name: grasping_pivot
    label: Grasping, by the wall
    demo: ../../demos/grasping_pivot.yaml
    scene: ../grasping_pivot_test.yaml
    objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer]
    paper: grasping_pivot
  - name: grasping
    label: Grasping
    demo: ../../demos/grasping.yaml
    scene: ../grasping_test.yaml
    objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer]
    paper: grasping
  - name: retrieval
    label: Retrieval
    demo: ../../demos/retrieval.yaml
    scene: ../retrieval_test.yaml
    objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer]
    paper: retrieval
  # ---- Table I, last column: the same grasping trials with goals straight from remap_x
  - name: grasping_ablation
    label: Grasping, no retarget_x
    demo: ../../demos/grasping.yaml
    scene: ../grasping_test.yaml
    objects: [cracker, cereal, cocoa, flapjack, oat, seasoning, wafer]
    retarget_x: false
    paper: grasping_ablation
  # ---- Table II, left: short objects need an extra pull away from the wall before the grasp
  - name: grasping_short
    label: Grasping, short objects
    demo: ../../demos/grasping_short.yaml
    scene: ../grasping_short_test.yaml
    objects: [camera, meat, onion]
    paper: grasping_short
  # ---- Table II, right: retargeting onto cracker from grasping demos on other objects
  - name: retarget_chocolate
    label: chocolate demo
    demo: ../../demos/grasping_chocolate.yaml
    scene: ../grasping_retarget_test.yaml
    objects: [cracker]
    paper: retarget_chocolate
  - name: retarget_coffee
    label: coffee demo
    demo: ../../demos/grasping_coffee.yaml
    scene: ../grasping_retarget_test.yaml
    objects: [cracker]
    paper: retarget_coffee
  - name: retarget_oat
    label: oat demo
    demo: ../../demos/grasping_oat.yaml
    scene: ../grasping_retarget_test.yaml
    objects: [cracker]
    paper: retarget_oat
  - name: retarget_salt
    label: salt demo
    demo: ../../demos/grasping_salt.yaml
    scene: ../grasping_retarget_test.yaml
    objects: [cracker]
    paper: retarget_salt

tables:
  - name: table1
    title: "Table I: extrinsic manipulation tasks on the 7 standard objects"
    cells: [avoidance, storage, grasping_pivot, grasping, retrieval, grasping_ablation]
  - name: table2_short
    title: "Table II (left): grasping short objects"
    cells: [grasping_short]
  - name: table2_retarget
    title: "Table II (right): retargeting onto cracker from other demos"
    cells: [retarget_chocolate, retarget_coffee, retarget_oat, retarget_salt]
    rows: cells

comparisons:
  - name: ablation
    title: "Ablation of retarget_x (Table I, last column) with Fisher's exact test"
    a: grasping
    b: grasping_ablation

# Sec. VI-D analyses the experiments of Sec. VI-A: Table I's task columns and the short objects.
failure_analysis: [avoidance, storage, grasping_pivot, grasping, retrieval, grasping_short]
