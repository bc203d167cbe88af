"""`extretarget generate` (a LeRobot dataset from a suite cell, and replays of its episodes) and
`extretarget view` (a trace or a dataset episode in rerun): parse, call the library, print."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import typer

from ..console import EXIT_FAILED, EXIT_INTERRUPTED, console, err_console, fail
from ..formats import FormatError


def generate(
    suite: Optional[Path] = typer.Argument(None, help="Suite YAML (e.g. scenes/suites/generalization.yaml)."),
    cell: Optional[str] = typer.Option(None, "--cell", help="The suite's cell whose trials make the episodes."),
    episodes: int = typer.Option(10, "--episodes", "-n", help="Successful episodes to collect."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Dataset directory (resumable)."),
    cameras: str = typer.Option("", "--cameras", metavar="front,wrist", help="RGB cameras to record (none: state only)."),
    image_size: str = typer.Option("128x128", "--image-size", metavar="WxH", help="Camera image size."),
    fps: int = typer.Option(10, "--fps", help="Dataset frame rate (divides the 60 Hz control rate)."),
    workers: int = typer.Option(min(2, os.cpu_count() or 1), "--workers", "-j",
                                help="Parallel worker processes (Ray: CPUs of a new local instance)."),
    ray: Optional[str] = typer.Option(None, "--ray", metavar="[ADDRESS]",
                                      help="Run as Ray tasks: bare for a new local instance, or a cluster's address."),
    keep_failed: bool = typer.Option(False, "--keep-failed", help="Keep failed trials too (flagged in the episodes table)."),
    seed: Optional[int] = typer.Option(None, "--seed", help="Seed of the trials' seeds (default: the suite's)."),
    max_trials: Optional[int] = typer.Option(None, "--max-trials", help="Trial budget (default 3N + 10)."),
    split: Optional[str] = typer.Option(None, "--split", metavar="tuning|held_out",
                                        help="With the suite's splits: whose trial seeds (default held_out)."),
    replay_dir: Optional[Path] = typer.Option(None, "--replay", metavar="DIR",
                                              help="Replay an episode of this dataset open loop instead."),
    episode: Optional[list[int]] = typer.Option(None, "--episode", help="Episode to replay (repeatable)."),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Show the progress bar."),
):
    """Trials of a suite cell on its drawn scenes until N successful episodes, written as a LeRobot v3.0 dataset."""
    from .cameras import parse_cameras, parse_size

    if replay_dir is not None:
        _replay(replay_dir, episode or [0])
        return
    if suite is None or cell is None or out is None:
        fail("generate needs SUITE, --cell and --out (or --replay DIR --episode K)")
    if episode:
        fail("--episode needs --replay DIR")
    from ..report.runner import RunnerError
    from .generate import generate as run

    try:
        cams = parse_cameras(cameras)
        size = parse_size(image_size)
        summary = run(suite, cell, episodes, out, fps=fps, cameras=cams, image_size=size, workers=workers,
                      use_ray=ray is not None, ray_address=ray, keep_failed=keep_failed, seed=seed,
                      max_trials=max_trials, split=split, console=err_console, progress=progress)
    except (FormatError, ValueError) as e:
        fail(str(e))
    except RunnerError as e:
        fail(str(e), EXIT_FAILED)
    except KeyboardInterrupt:
        fail(f"interrupted; finished episodes are kept in {out}, rerun the same command to resume", EXIT_INTERRUPTED)
    rate = summary.ran / summary.elapsed_s * 60 if summary.elapsed_s else 0.0
    console.print(f"{summary.episodes} episodes in {out} ({summary.successes} successes in {summary.trials} "
                  f"trials; ran {summary.ran} in {summary.elapsed_s:.1f} s, {rate:.0f} trials/min)", highlight=False)
    if summary.errors:
        fail(f"{len(summary.errors)} trials raised (tracebacks in {out / 'errors.jsonl'}): "
             f"{summary.errors[0]['error']}", EXIT_FAILED)
    if not summary.complete:
        fail(f"the trial budget ran out before {episodes} successes", EXIT_FAILED)


def _replay(root: Path, episodes: list[int]) -> None:
    from .generate import replay

    try:
        results = replay(root, episodes)
    except (FormatError, ValueError) as e:
        fail(str(e))
    near = sum(r.pos_err <= 0.01 for r in results)
    for k, r in zip(episodes, results):
        console.print(f"episode {k}: final object pose {_pose(r.replayed)} replayed, {_pose(r.recorded)} "
                      f"recorded: {r.pos_err * 100:.2f} cm, {r.rot_err_deg:.2f} deg apart ({r.ticks} ticks)",
                      highlight=False)
    console.print(f"{near} of {len(results)} replays end within 1 cm of the recorded final pose "
                  f"(largest difference {max(r.pos_err for r in results) * 100:.2g} cm)", highlight=False)


def _pose(p) -> str:
    return "[" + ", ".join(f"{v:.4f}" for v in p[:3]) + "]"


def view(
    source: Path = typer.Argument(..., help="A trace (.npz / .parquet from execute --trace) or a dataset directory."),
    episode: int = typer.Option(0, "--episode", help="The dataset's episode to show."),
    save: Optional[Path] = typer.Option(None, "--save", help="Write a rerun recording (.rrd) instead of opening the viewer."),
    png: Optional[Path] = typer.Option(None, "--png", help="Also draw a still of it with PyBullet (rerun needs a GPU to draw)."),
):
    """Show a trial in rerun: robot, object, wall, obstacles, goals G_i, contact forces, primitive timeline."""
    from ..view import render_png, view as show

    if save is not None and save.suffix != ".rrd":
        fail(f"--save {save}: a rerun recording is a .rrd file")
    try:
        if png is not None:
            render_png(source, png, episode=episode)
            console.print(f"wrote {png}", highlight=False)
        show(source, episode=episode, save=save)
    except (FormatError, ValueError) as e:
        fail(str(e))
    if save is not None:
        console.print(f"wrote {save}", highlight=False)
