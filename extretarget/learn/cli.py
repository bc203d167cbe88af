"""`extretarget train-push`: train the learned push from scratch and ship it (npz + json)."""

from __future__ import annotations

from pathlib import Path

import typer


def train_push(
    minutes: float = typer.Option(60.0, "--minutes", help="Wall-clock training budget (evaluations excluded)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the policy, the envs and the updates."),
    workers: int = typer.Option(2, "--workers", help="Env worker processes (one per core)."),
    eval_every: float = typer.Option(2.5, "--eval-every", help="Minutes of training between held-out evaluations."),
    output: Path = typer.Option(Path("policies/push.npz"), "-o", "--output",
                                help="Policy weights (.npz); metadata goes next to it (.json)."),
):
    """Train the push policy with PPO on a floating fingertip (needs the `train` extra: torch CPU)."""
    from ..cli import console, fail

    if minutes <= 0 or workers < 1 or eval_every <= 0:
        fail("--minutes and --eval-every must be positive and --workers at least 1")
    if output.suffix != ".npz":
        fail(f"-o must name an .npz file, got {output}")
    try:
        import torch  # noqa: F401
    except ImportError:
        fail("train-push needs torch: pip install '.[train]' --extra-index-url https://download.pytorch.org/whl/cpu")
    from .train import TrainConfig, train

    meta = train(output, TrainConfig(minutes=minutes, seed=seed, workers=workers, eval_every=eval_every),
                 console=console)
    ev = meta["evaluation"]
    console.print(f"wrote {output} and {output.with_suffix('.json')}: held-out fingertip success "
                  f"{ev['fingertip_heldout']['success']}% after {ev['minutes']} min "
                  f"(selected on validation {ev['validation']['success']}%)", highlight=False)
