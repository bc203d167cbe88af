"""One recorded trial run again alone, from its record (e.g. with a video): its demo, test scene,
object, seed and options, the drawn scene-family member and the model error it ran with."""

from __future__ import annotations

import os
from pathlib import Path

from threadpoolctl import threadpool_limits

from ..formats import Scene, TrialResult
from .runner import TRIALS_FILE, read_records


def find_record(out: str | Path, key: str) -> dict:
    """The record in OUT/trials.jsonl whose key starts with `key`, its demo and scene paths
    resolved against OUT (records store them relative to it; older ones absolute); ValueError if
    none or several."""
    records, _ = read_records(Path(out) / TRIALS_FILE)
    hits = [r for r in records if str(r.get("key", "")).startswith(key)]
    if len(hits) != 1:
        raise ValueError(f"{len(hits)} trials in {Path(out) / TRIALS_FILE} have a key starting {key!r} "
                         f"(give a longer prefix)" if hits else f"no trial with key {key!r} in {out}")
    return {**hits[0], **{k: os.path.normpath(Path(out).resolve() / hits[0][k])
                          for k in ("demo", "scene") if hits[0].get(k)}}


def rerun(record: dict, **options) -> TrialResult:
    """Run the trial of `record` again (options: video=, gui=, ... of `execute.run_trial`). The
    scene is rebuilt from the scene file and the recorded variant, and must be the recorded one."""
    from ..execute import run_trial, trial_scene

    t = TrialResult.model_validate(record)
    if t.scene_drawn is not None:
        drawn = trial_scene(Path(t.scene), object=t.object, seed=t.seed,
                            start_jitter=tuple(t.start_jitter), variant=t.variant)
        if drawn != Scene.model_validate(t.scene_drawn):
            raise ValueError(f"{t.scene} changed since the trial ran: it no longer gives the recorded scene")
    # One BLAS thread, as the suite's workers ran it (runner.THREAD_ENV): other thread counts sum
    # in another order, and a contact-rich trial can end otherwise on the last bits.
    with threadpool_limits(limits=1):
        return run_trial(Path(t.demo), Path(t.scene), object=t.object, seed=t.seed, retarget_x=t.retarget_x,
                         pose_noise=tuple(t.pose_noise), push=t.push or "designed",
                         start_jitter=tuple(t.start_jitter), perturb=t.perturb, variant=t.variant, **options)
