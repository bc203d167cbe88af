"""Experiments at scale (paper Sec. VI): suites of trials, a resumable parallel runner, statistics,
tables and plots.

    extretarget report run scenes/suites/paper.yaml --workers 2 --out out/paper [--ray [ADDRESS]]
    extretarget report run scenes/suites/robot_sim_heldout.yaml --backend robot-sim --out OUT
    extretarget report show out/paper

- `suite`: suite files (cells of demo x test scene x objects x trials, options) and the trial plan
  with deterministic seeds and content-hash keys.
- `runner`: process pool (spawn) or Ray tasks; DIR/trials.jsonl appended with fsync; resume by key;
  the backends (`sim`: PyBullet; `robot-sim`: `robot_sim.suite_trial`, a cell per trial).
- `stats`: Wilson intervals and Fisher's exact test (scipy).
- `tables`, `plots`: `show` from trial records only (results.md, results.csv, eval_info.json, PNG).
- `paper`: the paper's hardware numbers, with the citation.
"""
