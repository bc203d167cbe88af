"""Optional dependencies, imported where they are used so the core install stays light."""

from __future__ import annotations

import importlib


def import_extra(module: str, extra: str, purpose: str):
    """`module`, or a one-line ValueError naming the extra that installs it (the CLI exits 2)."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise ValueError(f"{purpose} needs {module.split('.')[0]}: pip install -e \".[{extra}]\"") from None
