"""Tracked poses against the truth of a rendered video (`synth.render_demo`'s truth.csv).

    python -m extretarget.perception.evaluate out/videos/grasping [out/videos/storage ...] [--demos DIR]

prints, per video, the tracking error (median and p95 over the frames tracked, position mm and
rotation deg), the frames where the hand hid the object and how many of them got a pose (must be 0),
other frames without a pose, and the tracking speed (frames per second of wall clock and of process
CPU time, decoding included). With `--demos DIR`, DIR/TASK.yaml (written by `record-demo --from-video`)
is compared with the rendered demo's primitives and true switch times.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from .video import TrackedVideo


@dataclass
class Accuracy:
    frames: int
    tracked: int
    pos_mm: tuple[float, float]          # median, p95
    rot_deg: tuple[float, float]
    hidden: int                          # frames the hand hid the object
    hidden_tracked: int                  # of those, frames that got a pose (a made-up pose if > 0)
    other_unseen: int                    # frames without a pose outside the hidden stretch
    fps: float                           # wall clock
    cpu_fps: float                       # process CPU time


def read_truth(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return a[:, 0], a[:, 1:4], a[:, 4:8], a[:, 8].astype(bool)


def accuracy(tv: TrackedVideo, truth: Path) -> Accuracy:
    t, xyz, quat, hidden = read_truth(truth)
    n = min(len(t), len(tv.t))
    if abs(len(t) - len(tv.t)) > 1:
        raise ValueError(f"{truth}: {len(t)} frames of truth, {len(tv.t)} frames in the video")
    seen = tv.seen[:n]
    dp = np.linalg.norm(tv.xyz[:n][seen] - xyz[:n][seen], axis=1) * 1e3
    dr = np.degrees((Rotation.from_quat(quat[:n][seen]).inv() * Rotation.from_quat(tv.quat[:n][seen])).magnitude())
    q = lambda a: (float(np.median(a)), float(np.percentile(a, 95))) if a.size else (np.nan, np.nan)
    return Accuracy(n, int(seen.sum()), q(dp), q(dr), int(hidden[:n].sum()), int((seen & hidden[:n]).sum()),
                    int((~seen & ~hidden[:n]).sum()), n / tv.seconds, n / tv.cpu_seconds)


def evaluate_dir(d: Path, progress=None):
    """Track the video of a `synth.render_demo` directory and compare it with its truth."""
    import yaml

    from .config import load_camera, load_tags
    from .video import track_video
    meta = yaml.safe_load((d / "meta.yaml").read_text())
    tags = load_tags(d / "tags.yaml")
    tv = track_video(d / meta["video"], load_camera(d / "camera.yaml"), tags, tags.objects[:1],
                     progress=progress)[tags.objects[0]]
    return tv, accuracy(tv, d / "truth.csv")


def demo_check(demo_path: Path, video_dir: Path) -> tuple[bool, float, str]:
    """(labels right, max |switch time error| s, summary) of a demo recorded from a rendered video."""
    import yaml

    from ..formats import load_demo
    meta = yaml.safe_load((video_dir / "meta.yaml").read_text())
    demo = load_demo(demo_path)
    labels = demo.primitives == meta["primitives"]
    n = len(meta["switch_times"])
    err = (float(np.max(np.abs(np.subtract(demo.switch_times, meta["switch_times"])), initial=0.0))
           if len(demo.switch_times) == n else float("inf"))
    return labels, err, (f"{'-'.join(demo.primitives)} (truth {'-'.join(meta['primitives'])}), switches "
                         + ", ".join(f"{x:.2f}" for x in demo.switch_times) + " (truth "
                         + ", ".join(f"{x:.2f}" for x in meta["switch_times"]) + ")")


def _parse(argv: list[str]) -> tuple[list[Path], Path | None]:
    """The video directories and --demos DIR; a bad argument or a directory that is not a rendered
    demo is one line from argparse, exit 2."""
    import argparse

    parser = argparse.ArgumentParser(prog="python -m extretarget.perception.evaluate", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("videos", nargs="+", type=Path, help="directories written by synth.render_demo")
    parser.add_argument("--demos", type=Path, help="directory of TASK.yaml written by record-demo --from-video")
    args = parser.parse_args(argv)
    for d in args.videos:
        missing = [f for f in ("meta.yaml", "tags.yaml", "camera.yaml", "truth.csv") if not (d / f).is_file()]
        if missing:
            parser.error(f"{d}: not a rendered demo (no {', '.join(missing)})")
    if args.demos is not None and not args.demos.is_dir():
        parser.error(f"--demos {args.demos}: no such directory")
    return args.videos, args.demos


def main(argv: list[str]) -> int:
    from rich.console import Console
    from rich.table import Table

    videos, demos = _parse(argv)
    table = Table(title="tag tracker vs rendered truth")
    for col in ("video", "frames", "tracked", "pos mm med/p95", "rot deg med/p95", "hidden", "hidden w/ pose",
                "other unseen", "fps wall/cpu"):
        table.add_column(col, no_wrap=True)
    worst = []
    for d in videos:
        _, a = evaluate_dir(d)
        table.add_row(d.name, str(a.frames), str(a.tracked), f"{a.pos_mm[0]:.2f} / {a.pos_mm[1]:.2f}",
                      f"{a.rot_deg[0]:.2f} / {a.rot_deg[1]:.2f}", str(a.hidden), str(a.hidden_tracked),
                      str(a.other_unseen), f"{a.fps:.0f} / {a.cpu_fps:.0f}")
        worst.append(a)
    console = Console(width=200)
    console.print(table)
    ok = all(a.pos_mm[0] <= 3 and a.rot_deg[0] <= 1 and a.pos_mm[1] <= 8 and a.rot_deg[1] <= 3
             and a.hidden_tracked == 0 for a in worst)
    if demos is not None:
        for d in videos:
            labels, err, text = demo_check(demos / f"{d.name}.yaml", d)
            ok &= labels and err <= 0.25
            console.print(f"{d.name}: labels {'right' if labels else 'WRONG'}, max switch-time error "
                          f"{err:.3f} s: {text}", highlight=False)
    console.print("acceptance (median <= 3 mm / 1 deg, p95 <= 8 mm / 3 deg, no pose while hidden"
                  + (", labels right, switches within 0.25 s" if demos else "") + f"): {'met' if ok else 'NOT met'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
