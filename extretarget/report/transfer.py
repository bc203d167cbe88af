"""`report show` for transfer suites (issue 17): contacts, failures per condition, perturbation
sweeps, and the designed beside the learned push.

- contacts: per cell, trials ended by a robot-environment collision (> 20 N, each named link ->
  body), trials with lighter robot-environment contact (their peak force and contact time), and
  trials in which the object struck an obstacle;
- failures per condition: for each of the suite's tables (a condition, e.g. nominal or realistic),
  failed/executed per primitive and per cell, with the task goal and move_robot_to as rows;
- sweeps: success against each single perturbation's level, per base cell, level 0 being the
  base cell itself (the same drawn scenes without model error); a PNG of curves per base cell;
- beside: the same suite run with another push controller (`report show DIR --beside DIR2`),
  side by side per cell, with the push's final position error (median, p95) per controller.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from ..formats import TrialResult
from .stats import Rate, failure_counts


def _trials(res, cell: str) -> list[TrialResult]:
    return [t for o in res.cells[cell].objects for t in res.by.get((cell, o), [])]


def _pctl(values: list[float], q: float) -> str:
    return "-" if not values else f"{np.percentile(values, q) * 100:.1f}"


# ----------------------------------------------------------------------------------- contacts
def contacts_table(res, csv_rows: list[dict], table_cls) -> tuple[object, dict]:
    columns = ["cell", "trials", "collisions > 20 N", "which (link -> body)", "trials with contact < 20 N",
               "their peak force, max [N]", "their contact time, median [s]", "object struck an obstacle"]
    rows, info = [], {}
    for name, c in res.cells.items():
        trials = _trials(res, name)
        if not trials:
            continue
        collided = [t for t in trials if t.collision is not None]
        which = Counter(f"{t.collision.a} -> {t.collision.b}" for t in collided)
        light = [t for t in trials if t.collision is None and t.robot_env_contacts]
        peaks = [max(s.peak_force for s in t.robot_env_contacts) for t in light]
        times = [sum(s.time for s in t.robot_env_contacts) for t in light]
        struck = [t for t in trials if t.object_obstacle_contacts]
        rows.append([c.label, str(len(trials)), str(len(collided)),
                     "; ".join(f"{k} ({v})" for k, v in which.most_common()) or "-",
                     str(len(light)), f"{max(peaks):.1f}" if peaks else "-",
                     f"{np.median(times):.2f}" if times else "-", str(len(struck))])
        info[name] = {"trials": len(trials), "collisions": len(collided), "collisions_by": dict(which),
                      "light_contact_trials": len(light), "light_peak_force_max": max(peaks) if peaks else None,
                      "light_contact_time_median": float(np.median(times)) if times else None,
                      "object_struck_obstacle": len(struck)}
        csv_rows.append({"table": "contacts", "row": name, "column": "collisions", "k": len(collided),
                         "n": len(trials)})
    return table_cls("contacts", "Robot-environment contact and collisions (paper Sec. III assumes none)",
                     columns, rows, ["a collision (a robot link pressing on the ground, wall or an obstacle "
                                     "above 20 N) ends its trial as a failure"]), info


# ----------------------------------------------------------------------------------- failures
def stage(t: TrialResult) -> str | None:
    """What ended a failed trial: collision, move_robot_to, retarget_q, plan, task_goal, or the primitive."""
    if t.success:
        return None
    reason = t.failure_reason or ""
    for prefix, name in (("collision", "collision"), ("move_robot_to", "move_robot_to"),
                         ("retarget_q", "retarget_q"), ("infeasible plan", "plan")):
        if reason.startswith(prefix):
            return name
    return t.failed_primitive or "unknown"


def condition_failures(res, spec: dict, csv_rows: list[dict], table_cls):
    """Per condition (a suite table): failed/executed per primitive and cell, and what ended the
    failed trials (stage)."""
    cells = [c for c in spec["cells"] if c in res.cells]
    counts, stages = {}, {}
    for c in cells:
        trials = _trials(res, c)
        counts[c] = failure_counts(trials)
        stages[c] = Counter(stage(t) for t in trials if not t.success)
    prims = list(dict.fromkeys(p for c in cells for p in counts[c]["attempts"]))
    rows = []
    for p in prims:
        row = [p]
        for c in cells:
            r = Rate(counts[c]["failures"].get(p, 0), counts[c]["attempts"].get(p, 0))
            row.append(r.frac() if r.n else "")
            csv_rows.append({"table": f"failures_{spec['name']}", "row": p, "column": c, "k": r.k, "n": r.n})
        rows.append(row)
    for st in ("collision", "move_robot_to", "retarget_q", "plan"):
        if any(stages[c].get(st) for c in cells):
            rows.append([f"ended by {st}"] + [str(stages[c].get(st, 0)) for c in cells])
    title = f"Failures per primitive, {spec['title']}"
    notes = ["failed / executed; task_goal: the task goal failing after every step succeeded; "
             "'ended by' rows: failed trials whose reason was a collision, a missed move_robot_to "
             "waypoint, no retarget_q contact or an infeasible plan"]
    return table_cls(f"failures_{spec['name']}", title, [""] + [res.cells[c].label for c in cells], rows, notes), \
        {c: {**counts[c], "stages": dict(stages[c])} for c in cells}


# ----------------------------------------------------------------------------------- sweeps
def sweeps(res, sweep_cells: dict, csv_rows: list[dict], table_cls):
    """sweep_cells: suite.json's "sweeps" (sweep -> base cell -> generated cells by level)."""
    if not sweep_cells:
        return None, {}
    bases = list(dict.fromkeys(b for per in sweep_cells.values() for b in per))
    n_levels = max(len(v) for per in sweep_cells.values() for v in per.values())
    info: dict = {}
    rows = []
    missing = 0
    for sw, per in sweep_cells.items():
        for b in bases:
            if b not in per:
                continue
            levels = [b, *per[b]]
            rates = [_paired_base(res, b, per[b]), *(res.rate(c) if c in res.cells else Rate(0, 0)
                                                     for c in per[b])]
            if not any(r.n for r in rates[1:]):     # this sweep did not run here
                missing += 1
                continue
            info.setdefault(b, {})[sw] = [{**r.as_dict(), "cell": c} for r, c in zip(rates, levels)]
            rows.append([res.cells[b].label, sw] + [r.frac() + (f" ({100 * r.rate:.0f}%)" if r.n else "")
                                                    for r in rates])
            for i, (r, c) in enumerate(zip(rates, levels)):
                csv_rows.append({"table": "sweeps", "row": f"{b}/{sw}", "column": str(i), "k": r.k, "n": r.n,
                                 "rate": "" if not r.n else round(r.rate, 4)})
    labels = {sw: _level_labels(res, per) for sw, per in sweep_cells.items()}
    columns = ["task", "perturbation", "none"] + \
        [f"level {i + 1}" for i in range(n_levels)]
    notes = ["level k: the perturbation's k-th range, drawn per trial; every level on the same drawn "
             "scenes (trial seeds), 'none' the base cell's trials of those seeds; levels: " +
             "; ".join(f"{sw}: {', '.join(v)}" for sw, v in labels.items())]
    if missing:
        notes.append(f"{missing} of {sum(len(per) for per in sweep_cells.values())} (task, perturbation) "
                     f"sweeps have no trials yet (not run: `report run --only CELL.SWEEP.LEVEL`)")
    return table_cls("sweeps", "Success against each single perturbation", columns, rows, notes), \
        {"by_cell": info, "levels": labels, "not_run": missing}


def _paired_base(res, base: str, levels: list[str]) -> Rate:
    """The base cell's trials on the seeds the sweep's levels ran (its level without perturbation)."""
    seeds = {t.seed for c in levels if c in res.cells for t in _trials(res, c)}
    trials = [t for t in _trials(res, base) if t.seed in seeds]
    return Rate(sum(t.success for t in trials), len(trials))


def _level_labels(res, per: dict) -> list[str]:
    cells = next(iter(per.values()))
    return [res.cells[c].label.rsplit(", ", 1)[-1] if c in res.cells else c for c in cells]


def sweep_curves(sweep_info: dict, labels: dict[str, str], out: Path) -> list[Path]:
    """One PNG per base cell: success (Wilson 95%) against the level of each perturbation."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plots import _bars

    paths = []
    for base, per in sweep_info.get("by_cell", {}).items():
        fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
        for j, (sw, entries) in enumerate(per.items()):
            rate, err = _bars(entries)
            x = np.arange(len(entries)) + (j - len(per) / 2) * 0.04   # apart, so the bars show
            ax.errorbar(x, rate, yerr=err, marker="o", capsize=3, label=sw)
        n = max(len(e) for e in per.values())
        ax.set_xticks(range(n), ["none"] + [f"level {i}" for i in range(1, n)])
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("success rate (Wilson 95% CI)")
        ax.set_title(f"{labels.get(base, base)}: success against single perturbations", fontsize=10)
        ax.legend(fontsize=7, ncols=3, loc="lower left")
        ax.grid(alpha=0.3)
        path = out / f"sweep_{base}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


# ----------------------------------------------------------------------------------- beside
def push_errors(trials: list[TrialResult]) -> list[float]:
    """Final position error of every push execution (m)."""
    return [s.final_pos_err for t in trials for s in t.steps
            if s.primitive == "push" and s.final_pos_err is not None]


def beside(res, other, csv_rows: list[dict], table_cls):
    """Cells of `res` beside the same cells of `other` (the suite run with the other push)."""
    def push_of(r):
        kinds = {t.push for t in r.records if t.push}
        return "/".join(sorted(kinds)) or "?"

    a, b = push_of(res), push_of(other)
    columns = ["cell", f"{a} push", f"{b} push", f"{a}: push final error median / p95 [cm]",
               f"{b}: push final error median / p95 [cm]"]
    rows, info = [], {}
    for name, c in res.cells.items():
        if name not in other.cells or "." in name:      # sweeps: only the conditions
            continue
        ra, rb = res.rate(name), other.rate(name)
        if not rb.n:
            continue
        ea, eb = push_errors(_trials(res, name)), push_errors(_trials(other, name))
        rows.append([c.label, f"{ra.frac()} = {ra.pct_ci()}", f"{rb.frac()} = {rb.pct_ci()}",
                     f"{_pctl(ea, 50)} / {_pctl(ea, 95)}" if ea else "-",
                     f"{_pctl(eb, 50)} / {_pctl(eb, 95)}" if eb else "-"])
        info[name] = {a: ra.as_dict(), b: rb.as_dict(),
                      "push_err_m": {a: _quantiles(ea), b: _quantiles(eb)}}
        csv_rows.append({"table": "beside", "row": name, "column": b, "k": rb.k, "n": rb.n})
    return table_cls("beside", f"{a} push beside {b} push (same trial seeds)", columns, rows,
                     ["push final error: object position to G_i at the end of each push execution"]), info


def _quantiles(v: list[float]) -> dict | None:
    if not v:
        return None
    return {"median": float(np.median(v)), "p95": float(np.percentile(v, 95)), "n": len(v)}
