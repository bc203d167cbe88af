"""The README and docs/ as a user meets them: the README is short and names no commit, no link
leaves the repository and every relative link resolves, CI runs the README's test command, the
generated parts are up to date, and the "your own task" walkthrough and the Python example run
as written."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from extretarget import docgen

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
#: user documentation: the README and docs/*.md (results' and experiments' own notes may name the
#: commit that produced them)
USER_DOCS = [README, *sorted((ROOT / "docs").glob("*.md"))]
ALL_DOCS = [README, *sorted((ROOT / "docs").rglob("*.md"))]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def _block(text: str, heading: str, lang: str) -> str:
    section = text.split(f"\n## {heading}", 1)[1].split("\n## ", 1)[0]
    return section.split(f"```{lang}\n", 1)[1].split("```", 1)[0]


def test_readme_is_a_short_guide_without_commits():
    text = README.read_text()
    assert len(text.splitlines()) <= 250
    for doc in USER_DOCS:
        # a hexadecimal word of 7+ characters with a digit and a letter: a commit hash
        hashes = [w for w in re.findall(r"\b[0-9a-f]{7,40}\b", doc.read_text())
                  if re.search(r"\d", w) and re.search(r"[a-f]", w)]
        assert not hashes, (doc.name, hashes)


@pytest.mark.parametrize("doc", ALL_DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_links_stay_in_the_repository_and_resolve(doc):
    for target in LINK.findall(doc.read_text()):
        if re.match(r"[a-z]+://|mailto:|#", target):
            continue
        path = (doc.parent / target.split("#", 1)[0]).resolve()
        assert path.is_relative_to(ROOT), f"{doc.name}: {target} leaves the repository"
        assert path.exists(), f"{doc.name}: {target} does not exist"


def test_ci_runs_the_readmes_test_command():
    command = _block(README.read_text(), "Two commands", "bash")
    tests = README.read_text().split("Install and run the tests", 1)[1].split("```bash\n", 1)[1].split("\n```")[0]
    assert command.strip() and tests.strip().endswith("python -m pytest")
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert tests.strip() in ci and ".ci/wheel_check.sh" in "\n".join(ci)


def test_generated_docs_are_up_to_date():
    assert docgen.check(ROOT) == [], "run `python -m extretarget.docgen`"


def _env() -> dict:
    # the commands of this interpreter's environment, wherever the test runs from
    return {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
            "COLUMNS": "80"}


def test_walkthrough_runs_as_written(tmp_path):
    script = _block(README.read_text(), "Your own task in ten minutes", "bash")
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=tmp_path, env=_env(),
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    mine = tmp_path / "mytask"
    for f in ("scenes/my_test.yaml", "demos/my_demo.yaml", "out/my_plan.yaml", "out/my_plan.png",
              "out/my_trial.json", "out/mine/results.md"):
        assert (mine / f).stat().st_size > 0, f
    assert "| overall | " in r.stdout and "## My task" in r.stdout     # report show --markdown


def test_python_example_runs(tmp_path):
    code = _block(README.read_text(), "From Python", "python")
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=_env(), capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "['push', 'pivot', 'grasp']" in r.stdout
