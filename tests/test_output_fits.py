"""What a user sees: `report show` fits 80 columns (piped or a narrow terminal) without cutting a
header, `--markdown` prints GitHub-flavoured tables, and `extretarget examples` refuses to
overwrite with one line, exit 2."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

from typer.testing import CliRunner

from extretarget.cli import app

PAPER = Path(__file__).resolve().parents[1] / "docs" / "results" / "paper"


def _show(tmp_path, *args) -> str:
    results = tmp_path / "paper"      # a copy: show writes its files beside the records
    shutil.copytree(PAPER, results)
    env = {"COLUMNS": "80", "PATH": str(Path(sys.executable).parent)}
    r = subprocess.run([str(Path(sys.executable).parent / "extretarget"), "report", "show", str(results),
                        "--no-write", *args], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_report_tables_fit_80_columns_with_every_header(tmp_path):
    out = _show(tmp_path)
    lines = out.splitlines()
    assert max(len(line) for line in lines) <= 80
    assert "…" not in out
    words = " ".join(out.split())            # a header may be folded over lines: compare the words
    cells = json.loads((PAPER / "eval_info.json").read_text())["cells"]
    tables = json.loads((PAPER / "suite.json").read_text())["suite"]["tables"]
    headers = [c for t in tables if t.get("rows", "objects") == "objects" for c in t["cells"]]
    assert headers
    for c in headers:                        # each column's header, whole (in the table or its legend)
        assert f"{cells[c]['label']} ({cells[c]['primitives']})" in words, c


def test_report_show_markdown(tmp_path):
    out = _show(tmp_path, "--markdown")
    assert out.startswith("# extretarget report: paper")
    tables = [line for line in out.splitlines() if line.startswith("|")]
    assert any(set(line) <= set("|-") for line in tables)            # the header rule |---|---|
    assert "| Avoidance | push-push | 35/35 |" in out


def test_examples_refuses_to_overwrite(tmp_path):
    assert CliRunner().invoke(app, ["examples", str(tmp_path)]).exit_code == 0
    assert (tmp_path / "scenes" / "suites" / "smoke.yaml").is_file()
    assert not (tmp_path / "scenes" / "__init__.py").exists()
    r = CliRunner().invoke(app, ["examples", str(tmp_path)])
    assert r.exit_code == 2
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and "exists" in lines[0]
