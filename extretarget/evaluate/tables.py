"""The success table every harness prints: markdown, one row per group, one column per condition,
cells k/n, and a totals row with the rate."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence


def success_table(records: Sequence, row: Callable, columns: Callable[[object], Iterable[str]],
                  row_title: str, success: Callable = lambda r: bool(r.success),
                  column_order: Sequence[str] | None = None, total: bool = True) -> str:
    """`row(r)` names a record's row, `columns(r)` every column it counts in (e.g. its controller
    at the wall, and its controller over all); rows and columns in order of first appearance
    unless `column_order` is given. An empty cell is '-'."""
    rows = list(dict.fromkeys(row(r) for r in records))
    seen = list(dict.fromkeys(c for r in records for c in columns(r)))
    cols = list(column_order) if column_order is not None else seen
    count: dict[tuple, list[int]] = {}
    for r in records:
        for c in columns(r):
            for key in ((row(r), c), (None, c)):
                k = count.setdefault(key, [0, 0])
                k[0] += success(r)
                k[1] += 1

    def cell(key, rate=False):
        if key not in count:
            return "-"
        k, n = count[key]
        return f"{k}/{n} ({100 * k / n:.1f}%)" if rate else f"{k}/{n}"

    lines = [f"| {row_title} | " + " | ".join(cols) + " |", "|---" * (1 + len(cols)) + "|"]
    lines += [f"| {o} | " + " | ".join(cell((o, c)) for c in cols) + " |" for o in rows]
    if total:
        lines.append("| **all** | " + " | ".join(cell((None, c), rate=True) for c in cols) + " |")
    return "\n".join(lines)
