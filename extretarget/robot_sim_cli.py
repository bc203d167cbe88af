"""`extretarget robot-sim`: the stand-in robot cell (library: extretarget.robot_sim)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .console import EXIT_FAILED, console, fail, parse_pair
from .formats import FormatError


def robot_sim(
    scene: Path = typer.Argument(..., help="Scene YAML: ground, wall, obstacles and object of the cell."),
    robot_config: Path = typer.Option(..., "--robot-config", help="robot.yaml to write once the robot is connectable."),
    truth: Path = typer.Option(..., "--truth", help="TRUTH.json to write on SIGINT / SIGTERM."),
    pose_noise: str = typer.Option("0,0", "--pose-noise", metavar="POS_M,ROT_DEG",
                                   help="Gaussian pose-stream noise, e.g. 0.005,2."),
    latency: float = typer.Option(0.0, "--latency", min=0.0, help="Pose-stream latency, s."),
    object_name: Optional[str] = typer.Option(None, "--object", help="Catalogue object replacing the scene's."),
    seed: int = typer.Option(0, "--seed", help="Seed of the pose-stream noise."),
    plan: Optional[Path] = typer.Option(None, "--plan", help="The trial's plan: the task goal of a scene without one."),
    hostname: Optional[str] = typer.Option(None, "--hostname", help="Bind the robot here (default: the first free 127.x.y.z)."),
    pose_address: str = typer.Option("tcp://127.0.0.1:*", "--pose-address", help="ZeroMQ endpoint of the pose stream."),
):
    """Serve a simulated FR3 (franky-sim, MuJoCo) in the scene, with an object pose stream, until Ctrl-C."""
    from .execute import task_goal
    from .formats import load_plan, load_scene
    from .robot_sim import CellOptions, require_franky_sim, serve

    noise = parse_pair(pose_noise, "--pose-noise", "POS_M,ROT_DEG")
    try:
        scene_m = load_scene(scene)
        if object_name is not None:
            scene_m = scene_m.with_object(object_name)
        plan_m = load_plan(plan) if plan is not None else None
    except (FormatError, ValueError) as e:
        fail(str(e))
    try:
        task_goal(scene_m, plan_m)
    except ValueError as e:
        fail(f"{scene}: {e}; pass --plan")
    try:
        require_franky_sim()
    except ValueError as e:
        fail(str(e))
    options = CellOptions(pose_noise=noise, latency=latency, seed=seed, pose_address=pose_address,
                          hostname=hostname)

    def ready(cell):
        console.print(f"robot-sim: FR3 at {cell.hostname}, poses on {cell.publisher.endpoint}; "
                      f"wrote {robot_config}; Ctrl-C to stop", highlight=False)

    import zmq

    try:
        result = serve(scene_m, robot_config, truth, options, plan=plan_m, on_ready=ready)
    except (OSError, zmq.ZMQError) as e:       # the robot's hostname or the pose port is taken
        fail(f"robot-sim could not start: {e}", EXIT_FAILED)
    except ValueError as e:                     # a scene the cell cannot model (a mesh object)
        fail(f"{scene}: {e}")
    verdict = "[green]success[/]" if result["success"] else f"[red]failure[/]: {result['reason']}"
    console.print(f"robot-sim: {verdict}; sim {result['sim_time']:.1f} s at {result['real_time_factor']:.2f}x "
                  f"real time, {result['poses_published']} poses; wrote {truth}", highlight=False)
