"""`extretarget report run|show`: run a suite of trials, and tables from the trial records."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import typer
from typer.core import TyperCommand

from ..console import EXIT_FAILED, EXIT_INTERRUPTED, console, err_console
from ..console import fail as _fail
from ..console import parse_pair
from ..formats import FormatError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Experiments at scale: run suites of trials, tables and plots (paper Sec. VI).")
EXIT_RUN_FAILED = EXIT_FAILED


class _OptionalRayAddress(TyperCommand):
    """Lets `--ray` stand alone (a new local instance) or take an ADDRESS, like click's optional
    values, which typer does not support: a bare `--ray` (last, or before another option) gets
    the value "local"."""

    def parse_args(self, ctx, args):
        args = list(args)
        for i, a in enumerate(args):
            if a == "--":
                break
            if a == "--ray" and (i + 1 == len(args) or args[i + 1].startswith("-")):
                args.insert(i + 1, "local")
                break
        return super().parse_args(ctx, args)


@app.command(cls=_OptionalRayAddress)
def run(
    suite: Path = typer.Argument(..., help="Suite YAML (e.g. scenes/suites/paper.yaml)."),
    workers: Optional[int] = typer.Option(None, "--workers", "-j", min=1,
                                          help="Parallel worker processes (Ray: CPUs of a new local "
                                               "instance); default one per CPU, 1 on robot-sim."),
    out: Optional[Path] = typer.Option(None, "--out", "-o",
                                       help="Results directory (default: out/<suite name>)."),
    ray: Optional[str] = typer.Option(None, "--ray", metavar="[ADDRESS]",
                                      help="Run as Ray tasks: bare for a new local instance, or the "
                                           "address of a running cluster (e.g. auto, ray://host:10001)."),
    only: Optional[list[str]] = typer.Option(None, "--only", help="Run only this cell (repeatable)."),
    pose_noise: Optional[str] = typer.Option(None, "--pose-noise", metavar="POS_M,ROT_DEG",
                                             help="Perception noise of every cell, overriding the suite."),
    push: Optional[str] = typer.Option(None, "--push", metavar="designed|learned",
                                       help="Push controller of every cell, overriding the suite "
                                            "(the same trial seeds: a paired comparison)."),
    trials: Optional[int] = typer.Option(None, "--trials", min=1,
                                         help="At most this many trials per object in every cell (the "
                                              "first ones: the same seeds; a rerun with more resumes)."),
    split: Optional[str] = typer.Option(None, "--split", metavar="tuning|held_out",
                                        help="With the suite's `splits`: which trial seeds to run "
                                             "(default held_out; tune on tuning)."),
    backend: str = typer.Option("sim", "--backend", metavar="sim|robot-sim",
                                help="Where trials run: PyBullet, or a fresh robot-sim cell per trial "
                                     "(franky-sim's MuJoCo FR3 through --backend franka, judged on "
                                     "its true pose)."),
    trial_fn: Optional[str] = typer.Option(None, "--trial-fn", metavar="MODULE:FUNC",
                                           help="The function that runs one trial (instead of --backend's)."),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Show the progress bar."),
):
    """Run a suite's trials in parallel; resumable: a rerun repeats no finished trial."""
    from .runner import BACKENDS, RunnerError, resolve_trial_fn, run_suite
    from .suite import load_suite, plan_trials
    from .tables import show as show_tables

    if backend not in BACKENDS:
        _fail(f"--backend must be {' or '.join(BACKENDS)}, not {backend!r}")
    if trial_fn is not None and backend != "sim":
        _fail("give --backend or --trial-fn, not both")
    trial_fn = trial_fn or BACKENDS[backend].trial_fn
    workers = workers or BACKENDS[backend].workers or os.cpu_count() or 1
    try:
        if backend == "robot-sim":
            from ..robot_sim import require_franky_sim
            require_franky_sim()   # else every trial would be recorded as a cell that did not start
        suite_model = load_suite(suite)
        if pose_noise is not None:
            suite_model = suite_model.with_pose_noise(parse_pair(pose_noise, "--pose-noise", "POS_M,ROT_DEG"))
        if push is not None:
            suite_model = suite_model.with_push(push)
        if trials is not None:
            suite_model = suite_model.with_trials(trials)
        plan = plan_trials(suite_model, split, backend)
        resolve_trial_fn(trial_fn)  # fail here, once, rather than in every worker
    except (FormatError, ValueError) as e:
        _fail(str(e))
    out = out or Path("out") / suite_model.name
    try:
        summary = run_suite(plan, out, workers=workers, trial_fn=trial_fn, use_ray=ray is not None,
                            ray_address=ray, only=only, console=err_console, progress=progress)
    except ValueError as e:
        _fail(str(e))
    except RunnerError as e:
        _fail(str(e), EXIT_RUN_FAILED)
    except KeyboardInterrupt:
        _fail(f"interrupted; finished trials are saved in {out / 'trials.jsonl'}, rerun the same "
              f"command to resume", EXIT_INTERRUPTED)
    rate = f", {summary.successes} succeeded" if summary.ran else ""
    console.print(f"{summary.planned} trials planned, {summary.already_done} already done, "
                  f"ran {summary.ran}{rate} in {summary.elapsed_s:.1f} s -> {out}", highlight=False)
    show_tables(out, console)
    if summary.errors:
        first = dict.fromkeys(e["error"] for e in summary.errors)
        for msg in list(first)[:5]:
            err_console.print(f"[bold red]trial error:[/] {msg}", highlight=False, soft_wrap=True)
        _fail(f"{len(summary.errors)} trials raised (tracebacks in {out / 'errors.jsonl'}); "
              f"they are not recorded, a rerun tries them again", EXIT_RUN_FAILED)


@app.command()
def show(
    results: Path = typer.Argument(..., help="Results directory of `report run` (holds trials.jsonl)."),
    write: bool = typer.Option(True, "--write/--no-write",
                               help="Write results.md, results.csv, eval_info.json, results.png."),
    beside: Optional[Path] = typer.Option(None, "--beside", metavar="DIR",
                                          help="Results of the same suite with the other push "
                                               "(`report run ... --push learned`), side by side."),
    markdown: bool = typer.Option(False, "--markdown", help="Print GitHub-flavoured markdown tables."),
):
    """Tables, statistics and a plot from trial records (never runs physics)."""
    from .tables import show as show_tables

    try:
        show_tables(results, console, write=write, beside=beside, markdown=markdown)
    except FileNotFoundError as e:
        _fail(str(e))
    if write:   # with --markdown, stdout is the markdown alone
        (err_console if markdown else console).print(f"wrote {results}/results.md, results.csv, eval_info.json, results.png",
                      highlight=False)


@app.command()
def rerun(
    results: Path = typer.Argument(..., help="Results directory of `report run` (holds trials.jsonl)."),
    key: str = typer.Argument(..., help="The trial's key, or a unique prefix of it."),
    video: Optional[Path] = typer.Option(None, "--video", help="Render the rollout headless (.gif or .mp4)."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Trial JSON to write."),
):
    """Run one recorded trial again alone: its drawn scene, model error, seed and options."""
    from ..render import check_video_path
    from .rerun import find_record, rerun as rerun_record

    try:
        if video is not None:
            check_video_path(video)
        record = find_record(results, key)
        result = rerun_record(record, video=video)
    except (FormatError, ValueError) as e:
        _fail(str(e))
    if output is not None:
        output.write_text(result.model_dump_json(indent=1))
    same = (result.success, result.failure_reason) == (record["success"], record.get("failure_reason"))
    verdict = "success" if result.success else f"failure in {result.failed_primitive}: {result.failure_reason}"
    console.print(f"{verdict} (recorded: {'the same' if same else record.get('failure_reason') or 'success'})",
                  highlight=False)

