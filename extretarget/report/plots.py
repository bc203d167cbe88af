"""Bar chart of success per cell, Wilson 95% intervals as error bars, the paper's hardware beside."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .stats import wilson


def _bars(entries: list[dict | None]) -> tuple[np.ndarray, np.ndarray]:
    """Rates and asymmetric error bars (2 x n) of {k, n} entries; NaN where absent or n = 0."""
    rate, err = np.full(len(entries), np.nan), np.zeros((2, len(entries)))
    for i, e in enumerate(entries):
        if e and e["n"]:
            rate[i] = e["k"] / e["n"]
            lo, hi = wilson(e["k"], e["n"])
            err[:, i] = rate[i] - lo, hi - rate[i]
    return rate, err


def success_chart(cells: dict[str, dict], path: str | Path, title: str) -> Path:
    """cells: eval_info.json's "cells" (label, sim {k, n}, paper {k, n} or None)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(cells)
    sim, sim_err = _bars([cells[c]["sim"] for c in names])
    hw, hw_err = _bars([cells[c]["paper"] for c in names])
    x = np.arange(len(names))
    width = 0.38
    fig, ax = plt.subplots(figsize=(max(6.0, 0.9 * len(names) + 2), 4.2), layout="constrained")
    ax.bar(x - width / 2, np.nan_to_num(sim), width, yerr=sim_err, capsize=3, color="tab:blue",
           label="simulation (ours)")
    has_hw = ~np.isnan(hw)
    ax.bar(x[has_hw] + width / 2, hw[has_hw], width, yerr=hw_err[:, has_hw], capsize=3,
           color="tab:gray", hatch="//", edgecolor="white", label="hardware (paper)")
    for i, c in enumerate(names):
        for side, e, rates, errs in ((-1, cells[c]["sim"], sim, sim_err), (1, cells[c]["paper"], hw, hw_err)):
            if e and e["n"]:  # k/n just above the interval
                ax.text(x[i] + side * width / 2, rates[i] + errs[1, i] + 0.01, f"{e['k']}/{e['n']}",
                        ha="center", va="bottom", fontsize=6)
    ax.set_xticks(x, [cells[c]["label"] for c in names], rotation=30, ha="right")
    ax.set_ylim(0, 1.25)  # the band above 1 holds the k/n labels and the legend
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.set_ylabel("success rate (Wilson 95% CI)")
    ax.set_title(title, fontsize=10)
    ax.legend(loc="upper center", ncols=2, fontsize=8, frameon=False, bbox_to_anchor=(0.5, 1.0))
    ax.grid(axis="y", alpha=0.3)
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
