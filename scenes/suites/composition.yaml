# Compositions beyond Table I (issue 28): push-pivot (the last step stands the object up at the
# wall, no grasp) and push-push-pivot-grasp (around an obstacle onto the wall), each demo on 20
# test scenes drawn from ranges about its test scene, as the generalization families do.
# Objects: 4 standard objects x 5 drawn scenes. The objects differ in footprint and standing
# height, so a cell tests the composition across objects as well as scenes (the demo object alone
# would leave object retargeting out); 4 x 5 gives each object as many scenes as the count allows.
#   extretarget report run scenes/suites/composition.yaml --workers 1 --out out/comp          (held-out seeds)
#   extretarget report run scenes/suites/composition.yaml --split tuning --workers 1 --out out/comp_tuning
# Tune on the tuning split only; report the held-out split.
name: composition
description: push-pivot and push-push-pivot-grasp on drawn scene families, nominal, held-out seeds
seed: 28
trials: 5                       # drawn scenes per object
splits:
  tuning: [0, 1000]             # trial indices (their seeds) for tuning
  held_out: [9000, 10000]       # for reporting: 1000-8999, studied once reported, are spent
start_jitter: [0.0, 0.0]        # the families draw the start

families:
  push_pivot:                   # as the grasping family: the same push to the wall and pivot
    wall_dx: 0.03
    wall_dyaw_deg: 5
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12
  push_push_pivot_grasp:        # as the avoidance family, with the wall the second push ends on
    wall_dx: 0.03
    wall_dyaw_deg: 5
    obstacle_dx: 0.02
    obstacle_dy: 0.02
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12

cells:
  - {name: push_pivot, label: Push-pivot, demo: ../../demos/push_pivot.yaml, scene: ../push_pivot_test.yaml,
     objects: [cracker, cereal, cocoa, wafer], family: push_pivot}
  - {name: push_push_pivot_grasp, label: Push-push-pivot-grasp, demo: ../../demos/push_push_pivot_grasp.yaml,
     scene: ../push_push_pivot_grasp_test.yaml, objects: [cracker, cereal, cocoa, wafer],
     family: push_push_pivot_grasp}

tables:
  - name: nominal
    title: "Compositions on scene families, nominal (the world is the scene file)"
    cells: [push_pivot, push_push_pivot_grasp]
