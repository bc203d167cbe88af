"""`extretarget train-push`: train the learned push (from scratch or from a checkpoint or policy) and
ship it (npz + json)."""

from __future__ import annotations

from pathlib import Path

import typer


def train_push(
    minutes: float = typer.Option(60.0, "--minutes", help="Wall-clock training budget (evaluations excluded)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the policy, the envs and the updates."),
    workers: int = typer.Option(2, "--workers", help="Env worker processes (one per core)."),
    eval_every: float = typer.Option(2.5, "--eval-every", help="Minutes of training between held-out evaluations."),
    effector: str = typer.Option("fingertip", "--effector", help="End effector: fingertip, hand (floating: "
                                 "the Panda's hand and closed fingers) or panda (the simulated arm, on the "
                                 "generalization suite's push steps: the gymnasium env extretarget/Push-v0, "
                                 "needs the `gym` extra)."),
    max_dist: float = typer.Option(0.30, "--max-dist", help="Training starts at most this far from the goal (m)."),
    open_x_max: float = typer.Option(0.52, "--open-x-max", help="Goals not at the wall (training and held-out) "
                                     "lie at x 0.35 m to this (m)."),
    reach: bool = typer.Option(False, "--reach", help="Keep the fingertip within the arm's reach (74 cm "
                               "from its base), as the hand always is."),
    settle: bool = typer.Option(False, "--settle", help="Success needs the object at rest in the goal "
                                "(training and held-out), as on the arm; else inside it."),
    init: Path = typer.Option(None, "--init", help="Continue from this checkpoint.pt, or start from a "
                              "policy .npz (actor only; its critic is learned first), e.g. to fine-tune on the hand."),
    init_std: float = typer.Option(0.09, "--init-std", help="Action std when starting from a policy .npz."),
    obstacles: bool = typer.Option(False, "--obstacles", help="Tasks with a box obstacle beside the path (60%), "
                                   "which the policy sees (8 more inputs); floating effectors only."),
    see_reach: bool = typer.Option(False, "--see-reach", help="The policy sees the arm's reach (4 more inputs: "
                                   "how far goal and effector are inside it, its direction); holds a fingertip too."),
    wall_x: tuple[float, float] = typer.Option((0.0, 0.0), "--wall-x", help="LO HI (m): the wall of the goals "
                                               "off it stands at an x drawn in this range (default: always 0.75).",
                                               show_default=False),
    n_validation: int = typer.Option(100, "--n-validation", help="Validation episodes per evaluation (they "
                                     "pick the shipped checkpoint)."),
    n_heldout: int = typer.Option(200, "--n-heldout", help="Held-out episodes per evaluation (the learning curve)."),
    lr: float = typer.Option(None, "--lr", help="Initial learning rate (default 3e-4; decays to 3e-5)."),
    output: Path = typer.Option(Path("policies/push.npz"), "-o", "--output",
                                help="Policy weights (.npz); metadata goes next to it (.json)."),
):
    """Train the push policy with PPO on a floating end effector or the simulated arm (needs the `train`
    extra: torch CPU)."""
    from ..console import console, fail

    if minutes <= 0 or workers < 1 or eval_every <= 0 or n_validation < 1 or n_heldout < 1:
        fail("--minutes and --eval-every must be positive and --workers, --n-validation and --n-heldout at least 1")
    from .env import EFFECTORS, OPEN_X_MAX
    if effector not in EFFECTORS:
        fail(f"--effector must be one of {', '.join(EFFECTORS)}, got {effector!r}")
    moved_wall = wall_x != (0.0, 0.0)
    if (obstacles or see_reach or moved_wall) and effector == "panda":
        fail("--obstacles, --see-reach and --wall-x train on a floating effector (fingertip or hand), not on the panda")
    if effector == "panda" and (max_dist != 0.30 or open_x_max != OPEN_X_MAX or reach):
        fail("--max-dist, --open-x-max and --reach shape the sampled tasks of the floating effectors; the panda "
             "trains on the suites' push steps on drawn scenes (extretarget.envs.push)")
    if effector == "panda":
        try:
            import gymnasium  # noqa: F401
        except ImportError:
            fail("--effector panda trains in the gymnasium env: pip install '.[gym]'")
    if moved_wall and not 0.6 <= wall_x[0] <= wall_x[1] <= 1.0:
        fail(f"--wall-x must be LO HI with 0.6 <= LO <= HI <= 1.0 m, got {wall_x[0]} {wall_x[1]}")
    if not 0.35 < open_x_max <= 0.72:
        fail("--open-x-max must lie in (0.35, 0.72] m (the task space's x range)")
    if max_dist <= 0.05 or (lr is not None and lr <= 0) or init_std <= 0:
        fail("--max-dist must exceed 0.05 m and --lr and --init-std be positive")
    if init is not None and not init.is_file():
        fail(f"--init: checkpoint not found: {init}")
    if output.suffix != ".npz":
        fail(f"-o must name an .npz file, got {output}")
    try:
        import torch  # noqa: F401
    except ImportError:
        fail("train-push needs torch: pip install '.[train]' --extra-index-url https://download.pytorch.org/whl/cpu")
    from .train import TrainConfig, ppo_config, train

    cfg = TrainConfig(minutes=minutes, seed=seed, workers=workers, eval_every=eval_every, effector=effector,
                      max_dist=max_dist, init=None if init is None else str(init), init_std=init_std,
                      obstacles=obstacles, open_x_max=open_x_max, reach=reach,
                      settle=settle, sees_reach=see_reach, wall_x=tuple(wall_x) if moved_wall else None,
                      n_validation=n_validation, n_heldout=n_heldout)
    try:
        meta = train(output, cfg, ppo_config(lr), console=console)
    except ValueError as e:                 # e.g. --init's inputs do not begin this observation
        fail(str(e))
    ev = meta["evaluation"]
    console.print(f"wrote {output} and {output.with_suffix('.json')}: held-out {effector} success "
                  f"{ev['heldout']['success']}% after {ev['minutes']} min "
                  f"(selected on validation {ev['validation']['success']}%)", highlight=False)
