"""Tracked poses against the truth of a rendered video (`synth.render_demo`'s truth.csv).

    python -m extretarget.perception.evaluate out/videos/grasping [out/videos/storage ...]

prints, per video, the tracking error (median and p95 over the frames tracked, position mm and
rotation deg), the frames where the hand hid the object and how many of them got a pose (must be 0),
other frames without a pose, and the tracking speed.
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
    fps: float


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
                    int((~seen & ~hidden[:n]).sum()), n / tv.seconds)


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


def main(argv: list[str]) -> int:
    from rich.table import Table

    from ..console import console
    table = Table(title="tag tracker vs rendered truth")
    for col in ("video", "frames", "tracked", "pos mm med/p95", "rot deg med/p95", "hidden", "hidden w/ pose",
                "other unseen", "fps"):
        table.add_column(col, no_wrap=True)
    for d in map(Path, argv):
        _, a = evaluate_dir(d)
        table.add_row(d.name, str(a.frames), str(a.tracked), f"{a.pos_mm[0]:.2f} / {a.pos_mm[1]:.2f}",
                      f"{a.rot_deg[0]:.2f} / {a.rot_deg[1]:.2f}", str(a.hidden), str(a.hidden_tracked),
                      str(a.other_unseen), f"{a.fps:.0f}")
    console.print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
