# A quick end-to-end check of the pipeline and the report (5 trials):
#   extretarget report run scenes/suites/smoke.yaml --workers 2 --out out/smoke
name: smoke
description: one trial per cell on two tasks, the ablation and a short object
seed: 0
trials: 1

cells:
  - name: grasping
    label: Grasping
    demo: ../../demos/grasping.yaml
    scene: ../grasping_test.yaml
    objects: [cracker, oat]
    paper: grasping
  - name: grasping_ablation
    label: Grasping, no retarget_x
    demo: ../../demos/grasping.yaml
    scene: ../grasping_test.yaml
    objects: [cracker]
    retarget_x: false
    paper: grasping_ablation
  - name: avoidance
    label: Avoidance
    demo: ../../demos/avoidance.yaml
    scene: ../avoidance_test.yaml
    objects: [cracker]
    paper: avoidance
  - name: grasping_short
    label: Grasping, short objects
    demo: ../../demos/grasping_short.yaml
    scene: ../grasping_short_test.yaml
    objects: [camera]
    paper: grasping_short

tables:
  - name: table1
    title: "Table I (smoke)"
    cells: [avoidance, grasping, grasping_ablation]
  - name: table2_short
    title: "Table II, short objects (smoke)"
    cells: [grasping_short]

comparisons:
  - name: ablation
    title: "Ablation of retarget_x (smoke)"
    a: grasping
    b: grasping_ablation
