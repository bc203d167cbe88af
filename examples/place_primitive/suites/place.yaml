# The place plugin on drawn scenes (issue 27): push-pivot-grasp-place on 10 test scenes drawn about
# scenes/place_test.yaml with the generalization suite's `grasping` family ranges (wall moved and
# turned, the object's start moved and turned), cracker (the demo object), nominal world.
# Needs the plugin installed (pip install -e examples/place_primitive).
#   extretarget report run examples/place_primitive/suites/place.yaml --workers 2 --out out/place     (held-out seeds)
#   extretarget report run examples/place_primitive/suites/place.yaml --split tuning --out out/place_tuning
# Tune on the tuning split only; report the held-out split.
name: place
description: push-pivot-grasp-place with the place plugin on 10 drawn scenes of the grasping family, held-out seeds
seed: 27
trials: 10
splits:
  tuning: [0, 1000]
  held_out: [1000, 2000]

families:
  grasping:                     # scenes/suites/generalization.yaml's `grasping`
    wall_dx: 0.03
    wall_dyaw_deg: 5
    start_dx: 0.03
    start_dy: 0.03
    start_dyaw_deg: 12

cells:
  - {name: place, label: "Push-pivot-grasp-place", demo: ../demos/push_pivot_grasp_place.yaml,
     scene: ../scenes/place_test.yaml, objects: [cracker], family: grasping}

tables:
  - name: place
    title: "Push-pivot-grasp-place (place plugin), drawn scenes"
    cells: [place]
