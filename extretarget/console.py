"""What every command prints through: stdout for results, stderr for errors, and the exit codes.

Bad input exits 2 with one line (file:line: field: message); an infeasible retargeting problem
exits 3; a failed trial or run exits 1; an interrupted run 130.
"""

from __future__ import annotations

import typer
from rich.console import Console

console = Console()
err_console = Console(stderr=True)

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INFEASIBLE = 3
EXIT_INTERRUPTED = 130


def parse_pair(text: str, option: str, metavar: str) -> tuple[float, float]:
    """Two non-negative numbers written `A,B` (e.g. --pose-noise 0.005,2); bad input fails, exit 2."""
    try:
        values = tuple(float(v) for v in text.split(","))
        if len(values) != 2 or min(values) < 0:
            raise ValueError
    except ValueError:
        fail(f"{option} must be {metavar} with two non-negative numbers, got {text!r}")
    return values


def import_pybullet_quietly() -> None:
    """PyBullet writes its build banner straight to file descriptor 2 when first imported; import it
    with that descriptor on /dev/null so the banner stays out of the commands' output."""
    import os
    import sys

    if "pybullet" in sys.modules:
        return
    sys.stderr.flush()
    saved, devnull = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 2)
    try:
        import pybullet  # noqa: F401
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


def fail(message: str, code: int = EXIT_BAD_INPUT) -> None:
    """Print one error line (no traceback) and exit with `code`."""
    err_console.print(f"[bold red]error:[/] {message}", highlight=False, soft_wrap=True)
    raise typer.Exit(code)
