"""Render the tag-tracker test videos: the scripted demonstrator of every Table I demo (as
`record-demo --from-sim`) filmed at 640x480 with tagged boxes, a hand hiding the object for 0.6 s,
and the ground truth. One directory per task: VIDEO, camera.yaml, tags.yaml, truth.csv, meta.yaml,
the tagged box (OBJ + texture atlas).

    python -m extretarget.perception.render_videos [-o out/videos] [--tasks avoidance,storage,...] [--fourcc FFV1]

Then `python -m extretarget.perception.evaluate out/videos/*` compares the tracker with the truth.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.progress import Progress

from extretarget.examples_data import folder
from extretarget.perception.synth import VideoSpec, render_demo

TABLE_I = {"avoidance": "avoidance_demo", "storage": "storage_demo", "grasping_pivot": "grasping_pivot_demo",
           "grasping": "grasping_demo", "retrieval": "retrieval_demo"}
SCENES = {**TABLE_I, "grasping_short": "grasping_short_demo"}
# Where a camera must stand higher: in retrieval the obstacles that box the object in hide its top tag
# from the default viewpoint, leaving one 22-pixel side tag (12 mm depth error, p95 12.3 mm); from
# here the top tag shows over them (p95 1.9 mm on every 12th frame).
EYE_OFFSET = {"retrieval": (-0.35, -0.30, 0.60)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", type=Path, default=Path("out/videos"))
    ap.add_argument("--tasks", default=",".join(TABLE_I), help="comma-separated, of: " + ", ".join(SCENES))
    ap.add_argument("--fourcc", default="mp4v", help="mp4v (lossy .mp4, default) or FFV1 (lossless .avi)")
    args = ap.parse_args()
    with Progress() as bar:
        for task in args.tasks.split(","):
            spec = VideoSpec(fourcc=args.fourcc)
            if task in EYE_OFFSET:
                spec = VideoSpec(fourcc=args.fourcc, eye_offset=EYE_OFFSET[task])
            job = bar.add_task(task, total=None)
            r = render_demo(folder("scenes") / f"{SCENES[task]}.yaml", task, args.out / task, spec,
                            progress=lambda i, n: bar.update(job, completed=i, total=n))
            bar.console.print(f"{task}: {r.video} ({'-'.join(r.primitives)}, switches "
                              + ", ".join(f"{x:.2f}" for x in r.switch_times)
                              + f" s, hidden {r.hidden[0]:.2f}-{r.hidden[1]:.2f} s)")


if __name__ == "__main__":
    main()
