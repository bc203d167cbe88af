"""`report show`: tables from trial records only (never physics).

Reads DIR/trials.jsonl and, if the runner wrote it, DIR/suite.json (the suite's layout and the keys
of its planned trials; records with other keys are stale results of an edited suite and are left
out). Builds: the suite's tables (Table I-style matrices: rows objects, columns cells, k/n, an
overall row with the Wilson 95% interval and the paper's hardware numbers), comparisons with a
Fisher exact test (the retarget_x ablation), a sim-vs-hardware summary, and per-primitive failure
rates as in the paper's Sec. VI-D. Writes results.md, results.csv, eval_info.json and results.png.
"""

from __future__ import annotations

import csv
import json
import math
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import pydantic
from rich.console import Console
from rich.measure import Measurement
from rich.table import Table as RichTable
from rich.text import Text

from ..formats import TrialResult
from ..formats.catalogue import catalogue
from . import paper
from .runner import LAYOUT_FILE, RUNS_FILE, TRIALS_FILE, read_records
from .stats import Rate, failure_counts, fisher, pvalue_str

HARDWARE = "hardware (paper)"
INFO_FILE = "eval_info.json"


# ----------------------------------------------------------------------------------- collect
@dataclass
class CellInfo:
    name: str
    label: str
    primitives: str
    objects: list[str]
    planned: dict[str, int]              # object -> planned trials (empty: unknown)
    paper: str | None = None


@dataclass
class Results:
    """The trial records of a results directory, grouped by (cell, object)."""

    suite: str
    cells: dict[str, CellInfo]
    by: dict[tuple[str, str], list[TrialResult]]
    tables: list[dict]
    comparisons: list[dict]
    failure_cells: list[str]
    issues: dict[str, int] = field(default_factory=dict)   # stale, unreadable, invalid, duplicate
    runs: list[dict] = field(default_factory=list)
    sweeps: dict = field(default_factory=dict)      # sweep -> base cell -> generated cells

    def rate(self, cell: str, obj: str | None = None) -> Rate:
        objs = [obj] if obj else self.cells[cell].objects
        k = n = 0
        planned: int | None = 0
        for o in objs:
            trials = self.by.get((cell, o), [])
            k += sum(t.success for t in trials)
            n += len(trials)
            p = self.cells[cell].planned.get(o)
            planned = None if p is None or planned is None else planned + p
        return Rate(k, n, planned)

    @property
    def records(self) -> list[TrialResult]:
        return [t for trials in self.by.values() for t in trials]


def collect(out: str | Path) -> Results:
    """Read a results directory: trials.jsonl and, if present, suite.json (from `report run`), or
    else the trial .json files in it (e.g. from `extretarget execute`)."""
    out = Path(out)
    if (out / TRIALS_FILE).exists():
        raw, unreadable = read_records(out / TRIALS_FILE)
    else:
        raw, unreadable = [], 0
        for f in sorted(out.glob("*.json")) if out.is_dir() else []:
            if f.name in (LAYOUT_FILE, INFO_FILE):
                continue
            try:
                raw.append(json.loads(f.read_text()))
            except ValueError:
                unreadable += 1
        if not raw:
            raise FileNotFoundError(f"no {TRIALS_FILE} or trial .json files in {out}")
    issues = Counter(unreadable=unreadable)
    records, seen = [], set()
    for r in raw:
        try:
            t = TrialResult.model_validate(r)
        except pydantic.ValidationError:
            issues["invalid"] += 1
            continue
        if t.key is not None and t.key in seen:  # two runners despite the lock, or a copied file
            issues["duplicate"] += 1
            continue
        seen.add(t.key)
        records.append(t)
    layout_path = out / LAYOUT_FILE
    layout = json.loads(layout_path.read_text()) if layout_path.exists() else None
    runs = read_records(out / RUNS_FILE)[0]
    results = _from_layout(layout, records, issues) if layout else _from_records(records, issues)
    results.runs = runs
    results.issues = {k: v for k, v in issues.items() if v}
    return results


def _from_layout(layout: dict, records: list[TrialResult], issues: Counter) -> Results:
    suite = layout["suite"]
    planned_key = {t["key"]: t for t in layout["trials"]}
    planned = Counter((t["cell"], t["object"]) for t in layout["trials"])
    cells = {}
    for c in suite["cells"]:
        cells[c["name"]] = CellInfo(
            name=c["name"], label=c["label"] or c["name"],
            primitives="-".join(layout["primitives"].get(c["name"], [])), objects=list(c["objects"]),
            planned={o: planned[(c["name"], o)] for o in c["objects"]}, paper=c.get("paper"))
    by: dict[tuple[str, str], list[TrialResult]] = defaultdict(list)
    for t in records:
        p = planned_key.get(t.key)
        if p is None:
            issues["stale"] += 1
            continue
        by[(p["cell"], p["object"])].append(t)
    tables = suite["tables"] or [{"name": "results", "title": suite["name"], "cells": list(cells),
                                  "rows": "objects"}]
    return Results(suite=suite["name"], cells=cells, by=dict(by), tables=tables,
                   comparisons=suite["comparisons"],
                   failure_cells=suite["failure_analysis"] or list(cells),
                   sweeps=layout.get("sweeps") or {})


def _from_records(records: list[TrialResult], issues: Counter) -> Results:
    """No suite layout: one cell per task (or demo), one table of everything."""
    cells: dict[str, CellInfo] = {}
    by: dict[tuple[str, str], list[TrialResult]] = defaultdict(list)
    for t in records:
        name = t.task or Path(t.demo).stem + ("" if t.retarget_x else "_no_retarget_x")
        info = cells.setdefault(name, CellInfo(name, name, "-".join(s.primitive for s in t.steps),
                                               [], {}))
        if t.object not in info.objects:
            info.objects.append(t.object)
        by[(name, t.object)].append(t)
    tables = [{"name": "results", "title": "results", "cells": list(cells), "rows": "objects"}]
    return Results(suite="(no suite.json)", cells=cells, by=dict(by), tables=tables, comparisons=[],
                   failure_cells=list(cells))


# ----------------------------------------------------------------------------------- build
@dataclass
class Table:
    name: str
    title: str
    columns: list[str]
    rows: list[list[str]]
    notes: list[str] = field(default_factory=list)


@dataclass
class Report:
    tables: list[Table]
    csv_rows: list[dict]
    info: dict
    readme: str = ""      # the README's generated part (readme_section)


def _paper_rate(key: str | None, objects: list[str]) -> Rate | None:
    """The paper's hardware k/n for a cell over the given objects (those the paper tested)."""
    if key is None:
        return None
    cell = paper.CELLS[key]
    tested = [o for o in objects if o in cell.successes]
    if not tested:
        return None
    return Rate(sum(cell.successes[o] for o in tested), cell.trials * len(tested))


def _csv(table: str, row: str, column: str, r: Rate | None, hw: Rate | None = None,
         p: float = math.nan) -> dict:
    lo, hi = r.ci if r else (math.nan, math.nan)
    return {"table": table, "row": row, "column": column,
            "k": r.k if r else "", "n": r.n if r else "",
            "planned": "" if r is None or r.planned is None else r.planned,
            "rate": "" if r is None or not r.n else round(r.rate, 4),
            "wilson_lo": "" if math.isnan(lo) else round(lo, 4),
            "wilson_hi": "" if math.isnan(hi) else round(hi, 4),
            "paper_k": hw.k if hw else "", "paper_n": hw.n if hw else "",
            "paper_rate": round(hw.rate, 4) if hw else "",
            "p_value": "" if math.isnan(p) else f"{p:.6g}"}


def _matrix(res: Results, spec: dict, csv_rows: list[dict]) -> Table:
    cells = [res.cells[c] for c in spec["cells"]]
    by_cell = spec.get("rows", "objects") == "cells"
    objects = list(dict.fromkeys(o for c in cells for o in c.objects))
    if by_cell:  # one row per cell (e.g. per demo), objects as columns
        columns = ["", "primitives", *objects]
        rows = []
        for c in cells:
            row = [c.label, c.primitives]
            for o in objects:
                r = res.rate(c.name, o) if o in c.objects else None
                row.append(r.frac() if r else "")
                csv_rows.append(_csv(spec["name"], c.label, o, r, _paper_rate(c.paper, [o])))
            rows.append(row)
        total = sum((res.rate(c.name) for c in cells), Rate(0, 0, 0))
        hw = [_paper_rate(c.paper, c.objects) for c in cells]
        hw_total = sum(hw, Rate(0, 0)) if all(hw) else None
        rows.append(["overall", "", f"{total.frac()} = {total.pct_ci()}"] + [""] * (len(objects) - 1))
        if hw_total:
            rows.append([HARDWARE, "", f"{hw_total.frac()} = {hw_total.pct()}"] + [""] * (len(objects) - 1))
        csv_rows.append(_csv(spec["name"], "overall", "all", total, hw_total))
    else:
        columns = [""] + [f"{c.label} ({c.primitives})" if c.primitives else c.label for c in cells]
        rows = []
        for o in objects:
            row = [o]
            for c in cells:
                r = res.rate(c.name, o) if o in c.objects else None
                row.append(r.frac() if r else "")
                csv_rows.append(_csv(spec["name"], o, c.name, r, _paper_rate(c.paper, [o])))
            rows.append(row)
        overall = [res.rate(c.name) for c in cells]
        rows.append(["overall"] + [f"{r.frac()} = {r.pct_ci()}" for r in overall])
        hw = [_paper_rate(c.paper, c.objects) for c in cells]
        if any(hw):
            rows.append([HARDWARE] + [f"{h.frac()} = {h.pct()}" if h else "" for h in hw])
        for c, r, h in zip(cells, overall, hw):
            csv_rows.append(_csv(spec["name"], "overall", c.name, r, h))
    notes = ["overall: success rate [Wilson 95% interval]"]
    if any(not res.rate(c.name).complete for c in cells):
        notes.append("* fewer trials finished than planned (rerun `report run` to resume)")
    return Table(spec["name"], spec["title"], columns, rows, notes)


def _comparison(res: Results, spec: dict, csv_rows: list[dict]) -> tuple[Table, dict]:
    a, b = res.cells[spec["a"]], res.cells[spec["b"]]
    objects = list(dict.fromkeys(a.objects + b.objects))
    hw_a, hw_b = _paper_rate(a.paper, a.objects), _paper_rate(b.paper, b.objects)
    have_hw = bool(hw_a and hw_b)
    columns = ["", a.label, b.label] + ([f"{a.label}, {HARDWARE}", f"{b.label}, {HARDWARE}"]
                                        if have_hw else [])
    rows = []
    for o in objects:
        row = [o]
        for c in (a, b):
            row.append(res.rate(c.name, o).frac() if o in c.objects else "")
        if have_hw:
            for c in (a, b):
                h = _paper_rate(c.paper, [o])
                row.append(h.frac() if h else "")
        rows.append(row)
    ra, rb = res.rate(a.name), res.rate(b.name)
    p_sim = fisher(ra.k, ra.n, rb.k, rb.n)
    p_hw = fisher(hw_a.k, hw_a.n, hw_b.k, hw_b.n) if have_hw else math.nan
    rows.append(["overall", f"{ra.frac()} = {ra.pct_ci()}", f"{rb.frac()} = {rb.pct_ci()}"]
                + ([f"{hw_a.frac()} = {hw_a.pct()}", f"{hw_b.frac()} = {hw_b.pct()}"] if have_hw else []))
    rows.append(["Fisher exact p", "", pvalue_str(p_sim)] + (["", pvalue_str(p_hw)] if have_hw else []))
    csv_rows.append(_csv(spec["name"], "overall", a.name, ra, hw_a))
    csv_rows.append(_csv(spec["name"], "overall", b.name, rb, hw_b, p_sim))
    title = spec.get("title") or f"{b.label} vs {a.label}"
    notes = [f"Fisher exact test (two-sided) of {b.label} against {a.label}"]
    ended_by = {}
    for c in (a, b):    # where each side's failures ended: the ablation's story in one line
        counts = failure_counts([t for o in c.objects for t in res.by.get((c.name, o), [])])
        ended = Counter(counts["ended"])
        if counts["unattributed"]:
            ended["no primitive"] = sum(counts["unattributed"].values())
        # most first, ties by name: the table must not depend on the order workers finished in
        ended_by[c.name] = dict(sorted(ended.items(), key=lambda pn: (-pn[1], pn[0])))
        if ended:
            notes.append(f"{c.label}: failed trials ended in "
                         + ", ".join(f"{p} {n}" for p, n in ended_by[c.name].items()))
    info = {"name": spec["name"], "a": a.name, "b": b.name, "sim": {"a": ra.as_dict(), "b": rb.as_dict(),
            "fisher_p": None if math.isnan(p_sim) else p_sim}, "failed_trials_ended_in": ended_by}
    if have_hw:
        info["paper"] = {"a": hw_a.as_dict(), "b": hw_b.as_dict(), "fisher_p": p_hw}
    return Table(spec["name"], title, columns, rows, notes), info


def _summary(res: Results, csv_rows: list[dict]) -> tuple[Table, dict]:
    columns = ["cell", "primitives", "sim", "sim rate [95% CI]", HARDWARE, "hardware rate",
               "Fisher p (sim vs hardware)"]
    rows, info = [], {}
    swept = {c for per in res.sweeps.values() for cells in per.values() for c in cells}
    for c in res.cells.values():
        if c.name in swept:      # in the sweeps table
            continue
        r, hw = res.rate(c.name), _paper_rate(c.paper, c.objects)
        p = fisher(r.k, r.n, hw.k, hw.n) if hw else math.nan
        rows.append([c.label, c.primitives, r.frac(), r.pct_ci(), hw.frac() if hw else "",
                     hw.pct() if hw else "", pvalue_str(p)])
        csv_rows.append(_csv("summary", c.name, "all", r, hw, p))
        info[c.name] = {"label": c.label, "primitives": c.primitives, "sim": r.as_dict(),
                        "by_object": {o: res.rate(c.name, o).as_dict() for o in c.objects},
                        "paper": hw.as_dict() if hw else None,
                        "fisher_p_vs_paper": None if math.isnan(p) else p}
    return Table("summary", "Simulation vs hardware (paper)", columns, rows,
                 [f"hardware numbers: {paper.CITATION}"]), info


def _failures(res: Results, csv_rows: list[dict]) -> tuple[Table, dict]:
    cat = catalogue()
    by_class: dict[str, list[TrialResult]] = defaultdict(list)
    for c in res.failure_cells:
        for o in res.cells[c].objects:
            cls = cat[o].object_class if o in cat else None
            by_class[cls or "other"].extend(res.by.get((c, o), []))
    classes = [c for c in ("standard", "short", "impossible", "other") if by_class.get(c)]
    counts = {cls: failure_counts(by_class[cls]) for cls in classes}
    prims = list(dict.fromkeys([*paper.FAILURE_RATES, *(p for c in counts.values() for p in c["attempts"])]))
    columns = ["primitive"]
    for cls in classes:
        columns += [f"{cls}: failed/executed", f"{cls}: rate", f"{cls}: {HARDWARE}"]
    columns.append("failed trials ended by it")
    rows = []
    n_failed = sum(not t.success for cls in classes for t in by_class[cls])
    for p in prims:
        row = [p]
        for cls in classes:
            r = Rate(counts[cls]["failures"].get(p, 0), counts[cls]["attempts"].get(p, 0))
            hw = paper.FAILURE_RATES.get(p, {}).get(cls)
            row += [r.frac(), r.pct(), "-" if hw is None else f"{100 * hw:.1f}%"]
            csv_rows.append({**_csv("failures", p, cls, r), "paper_rate": "" if hw is None else hw})
        ended = sum(counts[cls]["ended"].get(p, 0) for cls in classes)
        row.append(f"{ended}/{n_failed}")
        rows.append(row)
    unattributed = Counter()
    for cls in classes:
        unattributed.update(counts[cls]["unattributed"])
    notes = ["rate = failed executions / executions of the primitive, over cells "
             + ", ".join(res.failure_cells)]
    if unattributed:
        notes.append(f"{sum(unattributed.values())}/{n_failed} failed trials name no primitive: "
                     + "; ".join(f"{r} ({n})" for r, n in unattributed.most_common(5)))
    return Table("failures", "Per-primitive failure rates (paper Sec. VI-D)", columns, rows, notes), \
        {"cells": res.failure_cells, "by_class": counts, "paper": paper.FAILURE_RATES}


def identical_replicates(res: Results) -> dict:
    """(cell, object) groups whose trials all ran alike (outcome, reason, simulated time).

    With zero perception noise the simulation is deterministic and the seed varies nothing: such
    trials are copies of one trial, and an interval that counts them as independent is too narrow.
    """
    groups = {g: v for g, v in res.by.items() if len(v) >= 2}
    same = sorted(f"{c}/{o}" for (c, o), v in groups.items()
                  if len({(t.success, t.failure_reason, t.failed_primitive, round(t.sim_time, 6))
                          for t in v}) == 1)
    return {"groups": len(groups), "identical": len(same), "which": same}


def build_report(res: Results, beside: Results | None = None) -> Report:
    """beside: the same suite run with another push controller (a table side by side)."""
    from . import transfer

    csv_rows: list[dict] = []
    tables = [_matrix(res, spec, csv_rows) for spec in res.tables]
    comparisons = []
    for spec in res.comparisons:
        table, info = _comparison(res, spec, csv_rows)
        tables.append(table)
        comparisons.append(info)
    summary, cells_info = _summary(res, csv_rows)
    failures, failures_info = _failures(res, csv_rows)
    tables += [summary, failures]
    extra = {}
    contacts, extra["contacts"] = transfer.contacts_table(res, csv_rows, Table)
    tables.append(contacts)
    extra["failures_by_condition"] = {}
    if res.sweeps or any(t.variant or t.perturb for t in res.records):   # transfer suites
        for spec in res.tables:
            table, extra["failures_by_condition"][spec["name"]] = transfer.condition_failures(
                res, spec, csv_rows, Table)
            tables.append(table)
    sweeps, extra["sweeps"] = transfer.sweeps(res, res.sweeps, csv_rows, Table)
    if sweeps is not None:
        tables.append(sweeps)
    if beside is not None:
        table, extra["beside"] = transfer.beside(res, beside, csv_rows, Table)
        tables.append(table)
    codes = list(dict.fromkeys(r.get("code") for r in res.runs if r.get("ran")))
    if len(codes) > 1:
        summary.notes.append(f"trials come from runs of {len(codes)} code versions "
                             f"({', '.join(str(c) for c in codes)}): use a fresh --out to compare like with like")
    replicates = identical_replicates(res)
    if replicates["identical"]:
        summary.notes.append(
            f"{replicates['identical']} of {replicates['groups']} (cell, object) groups ran identical "
            f"trials (same outcome and simulated time): their seeds varied nothing (no perception "
            f"noise, no start jitter?), so n counts copies and the intervals are too narrow; set pose_noise or "
            f"start_jitter in the suite")
    planned = sum(sum(c.planned.values()) for c in res.cells.values())
    finished = len(res.records)
    splits = Counter(t.split for t in res.records if t.split)
    if splits:   # which seed range the numbers come from (tune on tuning, report held_out)
        for t in tables[:len(res.tables)]:
            t.notes.append("trial seeds: " + ", ".join(f"{k} split ({v} trials)" for k, v in splits.items()))
    if res.issues:
        tables[0].notes.append("ignored records: " + ", ".join(f"{v} {k}" for k, v in res.issues.items()))
    wall = [t.wall_time for t in res.records]
    info = {
        "suite": res.suite,
        "trials": {"planned": planned, "finished": finished,
                   "missing": max(planned - finished, 0), "ignored": res.issues},
        "cells": cells_info,
        "replicates": replicates,
        "comparisons": comparisons,
        "failures": failures_info,
        "timing": {"trial_wall_time_s": {"total": round(sum(wall), 3),
                                         "mean": round(sum(wall) / len(wall), 3) if wall else None,
                                         "max": round(max(wall), 3) if wall else None},
                   "sim_time_s": round(sum(t.sim_time for t in res.records), 3),
                   "runs": res.runs},
        "paper": paper.CITATION,
        **extra,
    }
    report = Report(tables, csv_rows, info)
    report.readme = readme_section(report, res)
    return report


# ----------------------------------------------------------------------------------- render
def to_markdown(report: Report, title: str) -> str:
    def esc(s: str) -> str:
        return s.replace("|", "\\|")

    out = [f"# {title}", ""]
    for t in report.tables:
        out += [f"## {t.title}", "", "| " + " | ".join(esc(c) for c in t.columns) + " |",
                "|" + "---|" * len(t.columns)]
        out += ["| " + " | ".join(esc(c) for c in row) + " |" for row in t.rows]
        out += [""] + [f"{n}  " for n in t.notes] + [""]
    return "\n".join(out)


def _rich_table(t: Table, headers: list[str], notes: list[str]) -> RichTable:
    rt = RichTable(title=t.title, caption="\n".join(notes) or None, title_justify="left",
                   caption_justify="left")
    for c in headers:   # fold, never truncate with an ellipsis
        rt.add_column(Text(c), overflow="fold")
    for i, row in enumerate(t.rows):
        rt.add_row(*row, end_section=i + 1 < len(t.rows) and t.rows[i + 1][0] == "overall")
    return rt


def print_report(report: Report, console: Console) -> None:
    """Rich tables; one wider than the console (80 columns, or piped) numbers its columns and
    names them in a legend below, so no header is folded mid-word."""
    for t in report.tables:
        rt = _rich_table(t, t.columns, t.notes)
        natural = Measurement.get(console, console.options.update_width(10_000), rt).maximum
        if len(t.columns) > 2 and natural > console.width:
            legend = [f"({i}) {c}" for i, c in enumerate(t.columns[1:], 1)]
            rt = _rich_table(t, [t.columns[0]] + [f"({i})" for i in range(1, len(t.columns))],
                             legend + t.notes)
        console.print(rt)


README_SECTION = "readme_section.md"


def readme_section(report: Report, res: Results) -> str:
    """The README's generated part, from the same numbers as results.md: for a transfer suite one
    line per condition table (its cells pooled, the lowest cell named) and per push beside; for
    any other suite its simulation-vs-hardware table."""
    cells = report.info["cells"]
    if not report.info.get("failures_by_condition"):
        summary = next(t for t in report.tables if t.name == "summary")
        return to_markdown(Report([summary], [], {}), "x").split("\n", 4)[4]   # the table, its notes
    lines = []
    for spec in res.tables:
        ran = [c for c in spec["cells"] if cells[c]["sim"]["n"]]     # `run --only` leaves some out
        if not ran:
            continue
        rates = [cells[c]["sim"] for c in ran]
        k, n = sum(r["k"] for r in rates), sum(r["n"] for r in rates)
        low = min(ran, key=lambda c: cells[c]["sim"]["rate"])
        hits = sum(report.info["contacts"][c]["collisions"] for c in ran)
        # only the sim backend's contact monitor records robot-environment contacts
        monitored = any(t.backend == "sim" for (c, _), trials in res.by.items() if c in ran for t in trials)
        lines.append(f"- {spec['title']}: {k}/{n} = {100 * k / max(n, 1):.1f}% over {len(rates)} tasks; "
                     f"lowest {cells[low]['label']} {cells[low]['sim']['k']}/{cells[low]['sim']['n']}; "
                     + (f"{hits} collisions > 20 N" if monitored else "robot-environment contacts not recorded"))
    beside = report.info.get("beside") or {}
    if beside:
        pushes = [p for p in next(iter(beside.values())) if p != "push_err_m"]
        pooled = {p: (sum(b[p]["k"] for b in beside.values()), sum(b[p]["n"] for b in beside.values()))
                  for p in pushes}
        low = min(beside, key=lambda c: beside[c][pushes[-1]]["rate"])
        lines.append(f"- {pushes[0]} push beside {pushes[-1]} push over {len(beside)} conditions: "
                     + ", ".join(f"{p} {k}/{n}" for p, (k, n) in pooled.items())
                     + f"; {pushes[-1]} lowest {cells[low]['label']} "
                       f"{beside[low][pushes[-1]]['k']}/{beside[low][pushes[-1]]['n']}")
    return "\n".join(lines) + "\n"


def write_report(report: Report, out: str | Path, title: str) -> list[Path]:
    """results.md, results.csv, eval_info.json, results.png in `out` (and sweep curves, the README
    section for a transfer suite); the paths written."""
    from .plots import success_chart
    from .transfer import sweep_curves

    out = Path(out)
    paths = [out / "results.md", out / "results.csv", out / INFO_FILE, out / "results.png"]
    paths[0].write_text(to_markdown(report, title) + "\n")
    with open(paths[1], "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(report.csv_rows[0]) if report.csv_rows else ["table"])
        writer.writeheader()
        writer.writerows(report.csv_rows)
    paths[2].write_text(json.dumps(report.info, indent=1) + "\n")
    success_chart(report.info["cells"], paths[3], title)
    labels = {c: v["label"] for c, v in report.info["cells"].items()}
    paths += sweep_curves(report.info.get("sweeps") or {}, labels, out)
    paths.append(out / README_SECTION)
    paths[-1].write_text(report.readme)
    return paths


def show(out: str | Path, console: Console | None = None, *, write: bool = True,
         beside: str | Path | None = None, markdown: bool = False) -> Report:
    """Build the report of `out`'s records, print it to `console` (rich tables, or with markdown
    the GitHub-flavoured markdown of results.md) and write its files."""
    res = collect(out)
    report = build_report(res, collect(beside) if beside is not None else None)
    if console is not None and markdown:
        console.out(to_markdown(report, f"extretarget report: {res.suite}"), highlight=False)
    elif console is not None:
        print_report(report, console)
    if write:
        write_report(report, out, f"extretarget report: {res.suite}")
    return report
