"""Evaluation under one roof: the suites and benchmarks that measure a part of the pipeline in the
sim backend and print a table, one entry point: `python -m extretarget.evaluate SUITE [ARGS]` (or
`python -m extretarget.evaluate.SUITE`). Their success tables are one (`tables.success_table`).

    primitives.py    each primitive's controller alone, from contact, per standard object
    retarget.py      retargeting on perturbed test scenes, every plan checked by PyBullet independently
    learned_push.py  a learned push policy: held-out tasks on its training effector, on the Panda, Table I

The whole pipeline's suites (the paper's tables, generalisation) are trials run by `report`
(`extretarget report run/show`), which reads trial files only; these harnesses sit above it.
"""
