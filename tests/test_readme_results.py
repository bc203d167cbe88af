"""The README's generated results blocks equal the committed results files, whose numbers are
those of their eval_info.json (`report show` writes both from the same trial records)."""

import json
import re
from pathlib import Path

import pytest

from extretarget.docgen import BLOCK

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"


def test_readme_blocks_are_the_committed_results_files():
    blocks = {m["src"]: m["body"].strip("\n") for m in BLOCK.finditer((ROOT / "README.md").read_text())}
    assert set(blocks) == {"docs/results/paper/readme_section.md",
                           "docs/results/generalization/readme_section.md",
                           "docs/results/composition/readme_section.md",
                           "docs/results/speed/readme_section.md",
                           "docs/results/video_demos/summary.md",
                           "docs/results/robot_sim/summary.md"}
    for src, body in blocks.items():
        assert body and body == (ROOT / src).read_text().strip("\n"), src


def _rows(section: str) -> list[list[str]]:
    return [[c.strip() for c in line.split("|")[1:-1]] for line in section.splitlines()
            if line.startswith("| ")]


def test_paper_block_numbers_are_those_of_eval_info():
    info = json.loads((RESULTS / "paper" / "eval_info.json").read_text())
    rows = {r[0]: r for r in _rows((RESULTS / "paper" / "readme_section.md").read_text())}
    assert len(rows) > 5
    for cell in info["cells"].values():           # every cell's k/n, interval and the paper's
        r, row = cell["sim"], rows[cell["label"]]
        lo, hi = r["wilson95"]
        assert row[2] == f"{r['k']}/{r['n']}" and f"[{100 * lo:.1f}, {100 * hi:.1f}]" in row[3]
        if cell["paper"]:
            assert row[4] == f"{cell['paper']['k']}/{cell['paper']['n']}"


def test_generalization_lines_are_those_of_eval_info():
    info = json.loads((RESULTS / "generalization" / "eval_info.json").read_text())
    layout = json.loads((RESULTS / "generalization" / "suite.json").read_text())
    section = (RESULTS / "generalization" / "readme_section.md").read_text()
    tables = layout["suite"]["tables"]
    assert tables
    for t in tables:                               # each condition pooled, its collisions counted
        k = sum(info["cells"][c]["sim"]["k"] for c in t["cells"])
        n = sum(info["cells"][c]["sim"]["n"] for c in t["cells"])
        hits = sum(info["contacts"][c]["collisions"] for c in t["cells"])
        line = next(ln for ln in section.splitlines() if ln.startswith(f"- {t['title']}: "))
        assert f": {k}/{n} = {100 * k / n:.1f}%" in line and f"; {hits} collisions > 20 N" in line
    learned = sum(b["learned"]["k"] for b in info["beside"].values())
    assert re.search(rf"learned {learned}/\d+", section)


def test_robot_sim_line_counts_its_records():
    rows = [json.loads(line) for line in (RESULTS / "robot_sim" / "table1.jsonl").read_text().splitlines()]
    line = (RESULTS / "robot_sim" / "summary.md").read_text()
    assert rows
    for task in {r["task"] for r in rows}:
        mine = [r for r in rows if r["task"] == task]
        ok = sum(bool(r["truth"] and r["truth"]["success"]) for r in mine)
        pb = sum(bool(r["pybullet"]["success"]) for r in mine)
        assert f" {ok}/{len(mine)} ({pb}/{len(mine)})" in line, task
