#!/usr/bin/env bash
# Regenerates the README quick start's pictures under docs/quickstart/ (run from the repository
# root, after `pip install -e .`). Headless: PyBullet's CPU renderer, no display needed.
set -euo pipefail
mkdir -p docs/quickstart out
# the plan: x_0, the goals G_i, the robot at each step's retarget_q
extretarget retarget demos/grasping.yaml scenes/grasping_test.yaml -o out/plan.yaml --png docs/quickstart/plan.png
# the rollout: Algorithm 1 on the simulated Panda (push, pivot, grasp), 10 frames per simulated second
extretarget execute demos/grasping.yaml scenes/grasping_test.yaml --backend sim --video docs/quickstart/rollout.gif -o out/trial.json
# The results chart is written by `report show` beside its trial records:
# docs/results/generalization/results.png by `extretarget report show docs/results/generalization
# --beside docs/results/generalization/learned`, and the README's main command writes out/paper/results.png.
# docs/dataset/: a generated episode as `extretarget view` shows it, drawn by PyBullet and matplotlib
# (rerun's viewer needs a GPU to draw); episode 0 is the cell's first trial whatever N and cameras
mkdir -p docs/dataset
extretarget generate scenes/suites/generalization.yaml --cell grasping --episodes 1 --out out/dataset_picture
extretarget view out/dataset_picture --episode 0 --png docs/dataset/view_episode0.png --save out/dataset_picture/episode0.rrd
