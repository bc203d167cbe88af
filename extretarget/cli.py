"""The `extretarget` command line: parses, calls library functions, prints (exit codes in console.py)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer

from .console import (EXIT_BAD_INPUT, EXIT_INFEASIBLE, console, err_console, fail, import_pybullet_quietly,
                      parse_pair)
from .formats import FormatError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="One-shot transfer of long-horizon extrinsic manipulation through contact retargeting.")


import_pybullet_quietly()   # before the command modules below import it


def _print_version(value: bool) -> None:
    if value:
        from importlib.metadata import version

        console.print(f"extretarget {version('extretarget')}", highlight=False)
        raise typer.Exit()


@app.callback()
def _main(version: bool = typer.Option(False, "--version", callback=_print_version, is_eager=True,
                                       help="Print the version and exit.")):
    pass


@app.command()
def examples(dest: Path = typer.Argument(..., help="Folder to create or fill (scenes/, demos/, policies/ go in).")):
    """Copy the built-in scenes (with the suites in scenes/suites/), demos and policies into DEST to edit."""
    from .examples_data import copy_examples

    try:
        for target in copy_examples(dest):
            console.print(f"wrote {target}/", highlight=False)
    except (FileExistsError, NotADirectoryError) as e:
        fail(str(e))


@app.command()
def validate(files: list[Path] = typer.Argument(..., help="Scene, demo, plan or suite YAML files.")):
    """Check scenes, demos, plans and experiment suites against the file formats."""
    from .formats import load_any
    from .formats.loader import read_yaml
    from .report.suite import load_suite

    bad = 0
    for f in files:
        try:
            data, _ = read_yaml(f)
            model = load_suite(f) if isinstance(data, dict) and "cells" in data else load_any(f)
        except FormatError as e:
            err_console.print(f"[bold red]error:[/] {e}", highlight=False, soft_wrap=True)
            bad += 1
            continue
        console.print(f"[green]ok[/] {f} ({type(model).__name__.lower()})", highlight=False)
    if bad:
        raise typer.Exit(EXIT_BAD_INPUT)


@app.command()
def retarget(
    demo: Path = typer.Argument(..., help="Demo YAML (its scene is the demo scene)."),
    scene: Path = typer.Argument(..., help="Test scene YAML."),
    output: Path = typer.Option(Path("plan.yaml"), "-o", "--output", help="Plan YAML to write."),
    no_retarget_x: bool = typer.Option(False, "--no-retarget-x",
                                       help="Paper ablation: goals straight from remap_x."),
    png: Optional[Path] = typer.Option(None, "--png", help="Render the plan to a PNG."),
    seed: int = typer.Option(0, "--seed", help="Seed of the solvers' restarts."),
):
    """Retarget a demonstration onto a test scene (remap_x, retarget_x, retarget_q) and write the plan."""
    from .formats import dump_yaml, load_demo, load_scene, to_yaml_dict
    from .retarget.plan import Infeasible, build_plan
    from .robot import RobotModelUnavailable

    try:
        demo_model = load_demo(demo)
        scene_model = load_scene(scene)
    except FormatError as e:
        fail(str(e))
    try:
        plan = build_plan(demo_model, scene_model, retarget_x=not no_retarget_x, seed=seed,
                          demo_path=demo, scene_path=scene, plan_path=output)
    except Infeasible as e:
        fail(f"infeasible: {e}", EXIT_INFEASIBLE)
    except RobotModelUnavailable as e:
        fail(f"{scene}: robot.model: {e}")
    dump_yaml(to_yaml_dict(plan), output)
    _print_plan(plan, output)
    if png is not None:
        from .render import render_plan
        render_plan(plan, scene_model, png)
        console.print(f"rendered {png}")


def _print_plan(plan, output: Path) -> None:
    from rich.table import Table

    table = Table(title=f"plan -> {output}")
    for col in ("step", "primitive", "object-env", "robot-object", "goal xyz (m)", "max residual", "ms"):
        table.add_column(col, overflow="fold")   # whole at 80 columns: folded, never cut
    for i, s in enumerate(plan.steps):
        worst = max(s.residuals.values(), default=0.0)
        table.add_row(str(i + 1), s.primitive, ",".join(s.contacts.object_env), s.contacts.robot_object,
                      "[" + ", ".join(f"{v:.3f}" for v in s.goal.xyz) + "]", f"{worst:.3f}", f"{s.solve_ms:.1f}")
    console.print(table)
    console.print(f"total solve {plan.diagnostics.total_solve_ms:.1f} ms, restarts {plan.diagnostics.restarts}")


@app.command()
def primitives():
    """List the primitives: built in and from installed plugins, with their contact configuration σ."""
    from rich.table import Table

    from .primitives import REGISTRY, PluginError

    table = Table(title="primitives")
    for col in ("name", "σ^x object-env", "σ^q robot-object", "from", "description"):
        table.add_column(col, overflow="fold")
    try:
        prims = list(REGISTRY.values())
    except PluginError as e:
        fail(str(e))
    for p in prims:
        sigma_q = p.robot_object or "none (the policy makes its contact)"
        if p.from_previous_contact:
            sigma_q += ", kept from the previous step"
        table.add_row(p.name, ", ".join(p.object_env) or "none", sigma_q, p.source, p.description)
    console.print(table)


# ----------------------------------------------------------------------------- demos (issue 4)
# record-demo and segment live in extretarget/demos/cli.py.
from .demos.cli import record_demo as _record_demo, segment as _segment  # noqa: E402

app.command("record-demo")(_record_demo)
app.command("segment")(_segment)

from .perception.cli import calibrate_camera as _calibrate_camera, track as _track  # noqa: E402

app.command("track")(_track)
app.command("calibrate-camera")(_calibrate_camera)

# ----------------------------------------------------------------------------- report (issue 5)
from .report.cli import app as _report_app  # noqa: E402

app.add_typer(_report_app, name="report")

# ----------------------------------------------------------------------------- train-push (issue 6)
from .learn.cli import train_push as _train_push  # noqa: E402

app.command("train-push")(_train_push)

# ----------------------------------------------------------------------------- robot-sim (issue 16)
from .robot_sim_cli import robot_sim as _robot_sim  # noqa: E402

app.command("robot-sim")(_robot_sim)

# ----------------------------------------------------------------------------- generate, view (issue 29)
from .dataset.cli import generate as _generate, view as _view  # noqa: E402
from .report.cli import _OptionalRayAddress  # noqa: E402

app.command("generate", cls=_OptionalRayAddress)(_generate)
app.command("view")(_view)

# ----------------------------------------------------------------------------- execute (issue 3)
@app.command()
def execute(
    demo: Path = typer.Argument(..., help="Demo YAML (its scene is the demo scene)."),
    scene: Path = typer.Argument(..., help="Test scene YAML."),
    backend: str = typer.Option("sim", "--backend", help="Where to run: sim (PyBullet) or franka (franky; needs --robot)."),
    plan: Optional[Path] = typer.Option(None, "--plan", help="Run a saved plan instead of retargeting."),
    object_name: Optional[str] = typer.Option(None, "--object", help="Catalogue object replacing the scene's."),
    seed: int = typer.Option(0, "--seed", help="Seed of perception noise and solver restarts."),
    pose_noise: str = typer.Option("0,0", "--pose-noise", metavar="POS_M,ROT_DEG",
                                   help="Gaussian tracker noise, e.g. 0.005,2."),
    no_retarget_x: bool = typer.Option(False, "--no-retarget-x", help="Paper ablation: goals from remap_x."),
    start_jitter: str = typer.Option("0,0", "--start-jitter", metavar="POS_M,YAW_DEG",
                                     help="Place the object up to this far / turned from the scene's pose, from --seed."),
    push: str = typer.Option("designed", "--push", help="Push controller."),
    push_policy: Optional[Path] = typer.Option(None, "--push-policy", help="The learned push's policy .npz "
                                               "(default: policies/push.npz); needs --push learned."),
    perturb: Optional[str] = typer.Option(None, "--perturb", metavar="KEY=VALUE,...",
                                          help="Model error of the simulated world, e.g. friction=0.7,mass=1.3,"
                                               "size=0.005,latency=0.05,wall=0.01:2 (also friction_ground|wall|"
                                               "obstacles|fingers, noise=POS_M:ROT_DEG, drop=P)."),
    video: Optional[Path] = typer.Option(None, "--video", help="Render the rollout headless (.gif or .mp4)."),
    gui: bool = typer.Option(False, "--gui", help="Show the PyBullet GUI."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Trial JSON to write."),
    trace: Optional[Path] = typer.Option(None, "--trace", help="Write every control tick's observation and "
                                         "command (.npz, or .parquet with the dataset extra)."),
    robot: Optional[Path] = typer.Option(None, "--robot", help="robot.yaml (--backend franka): FCI, pose stream, limits."),
    dry_run: bool = typer.Option(False, "--dry-run", help="franka: connect, plan, print every motion; move nothing."),
    confirm: bool = typer.Option(False, "--confirm", help="franka: wait for Enter before each primitive."),
):
    """Run the retargeted task (paper Algorithm 1) on a simulated Panda or a Franka and report the outcome."""
    import logging

    from rich.logging import RichHandler

    from .execute import run_trial

    if backend not in ("sim", "franka"):
        fail(f"unknown backend {backend!r} (available: sim, franka)")
    recorder = None
    if trace is not None:
        from .trace import Trace, check_trace_path
        try:
            check_trace_path(trace)
        except ValueError as e:
            fail(str(e))
        recorder = Trace()
    if backend == "franka":
        from .franka_cli import execute_franka
        try:
            execute_franka(demo, scene, robot, plan=plan, object_name=object_name, seed=seed,
                           retarget_x=not no_retarget_x, push=push, push_policy=push_policy, dry_run=dry_run,
                           confirm=confirm, output=output, pose_noise=pose_noise, start_jitter=start_jitter,
                           video=video, gui=gui, trace=recorder)
        finally:
            if recorder is not None and len(recorder):
                recorder.save(trace)      # also the ticks of a trial a failure or stop ended early
        return
    if robot is not None or dry_run or confirm:
        fail("--robot, --dry-run and --confirm need --backend franka")
    noise = parse_pair(pose_noise, "--pose-noise", "POS_M,ROT_DEG")
    jitter = parse_pair(start_jitter, "--start-jitter", "POS_M,YAW_DEG")
    if push_policy is not None and push != "learned":
        fail("--push-policy needs --push learned")
    if perturb is not None:
        from .backends.perturb import Perturbation
        try:
            perturb = Perturbation.parse(perturb)
        except ValueError as e:
            fail(str(e))
    if push_policy is not None and not push_policy.is_file():
        fail(f"--push-policy: policy not found: {push_policy}")
    if video is not None:
        from .render import check_video_path
        try:
            check_video_path(video)
        except ValueError as e:
            fail(str(e))
    for path in (output, video, trace):
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
    logging.basicConfig(level=logging.INFO, format="%(message)s", handlers=[
        RichHandler(console=err_console, show_path=False, show_level=False)])
    try:
        with err_console.status("executing..."):
            result = run_trial(demo, scene, object=object_name, seed=seed, retarget_x=not no_retarget_x,
                               pose_noise=noise, push=push, plan=plan, video=video, gui=gui,
                               start_jitter=jitter, push_policy=push_policy, perturb=perturb, trace=recorder)
    except (FormatError, ValueError) as e:
        fail(str(e))
    if output is not None:
        output.write_text(result.model_dump_json(indent=1))
    if recorder is not None:
        recorder.save(trace)
    for st in result.steps:
        mark = "[green]ok[/]" if st.success else f"[red]failed[/] {st.failure_reason}"
        console.print(f"  {st.primitive:6s} {mark}  ({st.sim_time:.1f} s, goal error "
                      f"{(st.final_pos_err or 0) * 100:.1f} cm / {st.final_rot_err_deg or 0:.0f} deg)",
                      highlight=False)
    for c in result.robot_env_contacts:
        console.print(f"  contact: {c.a} on {c.b}, peak {c.peak_force:.1f} N for {c.time:.2f} s", highlight=False)
    for c in result.object_obstacle_contacts:
        console.print(f"  object struck {c.b}: peak {c.peak_force:.1f} N for {c.time:.2f} s", highlight=False)
    verdict = "[bold green]success[/]" if result.success else (
        f"[bold red]failure[/] in {result.failed_primitive}: {result.failure_reason}")
    console.print(f"{verdict}  (sim {result.sim_time:.1f} s, wall {result.wall_time:.1f} s, "
                  f"{result.sim_time / max(result.wall_time, 1e-9):.0f}x real time)", highlight=False)
    if video is not None:
        console.print(f"video: {video}")
    if trace is not None:
        console.print(f"trace: {trace} ({len(recorder)} ticks)")
    if not result.success:
        raise typer.Exit(1)


def main() -> None:  # pragma: no cover - console entry for `python -m extretarget`
    try:
        app()
    except FormatError as e:
        err_console.print(f"[bold red]error:[/] {e}")
        sys.exit(EXIT_BAD_INPUT)


if __name__ == "__main__":  # pragma: no cover
    main()
