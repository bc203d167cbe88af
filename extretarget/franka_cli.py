"""`extretarget execute --backend franka`: parses and prints; the work is `robot_trial.run_robot_trial`."""

from __future__ import annotations

import logging
from pathlib import Path

import typer

from .console import EXIT_FAILED, EXIT_INTERRUPTED, console, err_console, fail
from .formats import FormatError


def execute_franka(demo: Path, scene: Path, robot: Path | None, *, plan, object_name, seed: int,
                   retarget_x: bool, push: str, push_policy, dry_run: bool, confirm: bool,
                   output: Path | None, pose_noise: str, start_jitter: str, video, gui: bool,
                   trace=None) -> None:
    """`trace`: the `trace.Trace` to record into (its path is the caller's to save)."""
    from rich.logging import RichHandler

    from .formats.robot_config import load_robot_config
    from .robot_trial import run_robot_trial

    if robot is None:
        fail("--backend franka needs --robot robot.yaml")
    for option, value, default in (("--pose-noise", pose_noise, "0,0"), ("--start-jitter", start_jitter, "0,0"),
                                   ("--video", video, None), ("--gui", gui, False)):
        if value != default:
            fail(f"{option} is for --backend sim (a robot's noise and placement are real)")
    if push_policy is not None and push != "learned":
        fail("--push-policy needs --push learned")
    try:
        cfg = load_robot_config(robot)
    except FormatError as e:
        fail(str(e))
    import importlib.util

    for module in ("franky", "zmq"):
        if importlib.util.find_spec(module) is None:
            fail(f"--backend franka needs {module} (pip install -e \".[franka]\"; a Panda: README, Real robot bring-up)")
    if output is not None:
        output.parent.mkdir(parents=True, exist_ok=True)
    logging.basicConfig(level=logging.INFO, format="%(message)s", handlers=[
        RichHandler(console=err_console, show_path=False, show_level=False)])

    def ask(i, step):
        console.print(f"step {i + 1}: [bold]{step.primitive}[/] toward G_i "
                      f"{[round(v, 3) for v in step.goal.xyz]}", highlight=False)
        input("  Enter to run it, Ctrl-C to stop the robot and abort: ")

    try:
        result = run_robot_trial(demo, scene, cfg, object=object_name, seed=seed, retarget_x=retarget_x,
                                 push=push, plan=plan, push_policy=push_policy, dry_run_only=dry_run,
                                 confirm=ask if confirm else None,
                                 say=lambda line: console.print(line, highlight=False, soft_wrap=True),
                                 trace=trace)
    except (FormatError, ValueError) as e:
        fail(str(e))
    if output is not None:
        tmp = output.with_name(output.name + ".tmp")
        tmp.write_text(result.model_dump_json(indent=1))
        tmp.replace(output)
    for st in result.steps:
        mark = "[green]ok[/]" if st.success else f"[red]failed[/] {st.failure_reason}"
        console.print(f"  {st.primitive:6s} {mark}  ({st.sim_time:.1f} s, goal error on the observed pose "
                      f"{(st.final_pos_err or 0) * 100:.1f} cm / {st.final_rot_err_deg or 0:.0f} deg)",
                      highlight=False)
    if result.dry_run is not None:
        if result.dry_run["refused"]:
            err_console.print(f"[bold red]refused:[/] {result.dry_run['refused']}", highlight=False)
            raise typer.Exit(EXIT_FAILED)
        return
    if result.success:
        console.print(f"[bold green]success[/] (judged on the observed pose; robot {result.sim_time:.1f} s, "
                      f"wall {result.wall_time:.1f} s)", highlight=False)
        return
    word = "aborted" if result.aborted else "failure"
    console.print(f"[bold red]{word}[/] in {result.failed_primitive}: {result.failure_reason}", highlight=False)
    interrupted = result.aborted and "Ctrl-C" in (result.failure_reason or "")
    raise typer.Exit(EXIT_INTERRUPTED if interrupted else EXIT_FAILED)
