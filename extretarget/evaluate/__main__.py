"""`python -m extretarget.evaluate SUITE [ARGS]`: one entry point for the harnesses."""

from __future__ import annotations

import sys

SUITES = ("primitives", "retarget", "learned_push")


def main(argv=None) -> None:
    import importlib

    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] not in SUITES:
        print(f"usage: python -m extretarget.evaluate {{{','.join(SUITES)}}} [ARGS] (--help after the suite)",
              file=sys.stderr)
        raise SystemExit(2)
    importlib.import_module(f"extretarget.evaluate.{argv[0]}").main(argv[1:])


if __name__ == "__main__":
    main()
