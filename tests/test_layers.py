"""The house: every import in extretarget/ points down the declared layers, and there is no cycle.

Parses each module with `ast` (module-level and function-level imports, relative ones resolved),
so a lazy import inside a function counts the same as one at the top. A failure names the
importing file and line.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "extretarget"

#: Bottom to top. A module may import its own unit and any unit of a LOWER layer, nothing else;
#: units sharing a layer do not import each other. A unit is a top-level module or package of
#: extretarget; every command-line module (`*/cli.py`, `*_cli.py`) belongs to the CLI layers.
LAYERS: list[tuple[str, ...]] = [
    ("geometry", "console", "hardware", "extras", "examples_data"),  # leaves: rigid transforms,
                                          # console output, arm/hand facts, optional imports, the
                                          # built-in scenes / demos / policies
    ("robot",),                           # the arm model: kinematics, collision geometry (arrays in)
    ("formats", "trace"),                 # pydantic models of the files (FORMATS.md); the per-tick trace
    ("contacts",),                        # one contact requirement per file (paper IV-B)
    ("backends", "families"),             # sim / franka backends; scene families
    ("primitives", "render"),             # controllers + σ (IV-A); pictures of a sim world / a plan
    ("retarget",),                        # remap_x, retarget_x, retarget_q, the plan (IV-C)
    ("execute",),                         # Algorithm 1 (IV-E)
    ("robot_trial", "demos", "report"),   # a real-robot trial; demonstrations (IV-D); trial runner, tables
    ("robot_sim", "perception", "dataset"),  # robot-sim trials; pose tracking from video; LeRobot
                                          # datasets of suite trials (generate, replay)
    ("envs",),                            # gymnasium envs over the executor on drawn scenes; the push's reward
    ("learn", "view"),                    # training only: environments, PPO, the training loop;
                                          # a trace or dataset episode in rerun
    ("evaluate",),                        # suites and benchmarks (learned_push runs the training envs)
    ("subcli",),                          # the sub-commands' CLIs
    ("cli",),                             # the main Typer app that registers them
    ("docgen",),                          # the generated docs (docs/cli.md from the app)
]
RANK = {unit: i for i, layer in enumerate(LAYERS) for unit in layer}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def unit(module: str) -> str:
    """The layer unit of a dotted module name (extretarget.x.y -> x; CLIs -> subcli / cli)."""
    parts = module.split(".")[1:]
    if not parts:
        return "extretarget"
    if parts in (["cli"], ["__main__"]):
        return "cli"
    if parts[-1] == "cli" or parts[-1].endswith("_cli"):
        return "subcli"
    return parts[0]


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def imports(mods: dict[str, Path]):
    """(importer, imported, path, line) for every extretarget import, the imported name resolved to a
    module (`from pkg import submodule` -> pkg.submodule, `from mod import name` -> mod)."""
    for name, path in mods.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join(base + ([node.module] if node.module else []))
                else:
                    base = node.module or ""
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base for a in node.names]
            else:
                continue
            for t in dict.fromkeys(targets):
                if t == "extretarget" or t.startswith("extretarget."):
                    yield name, t, path, node.lineno


def where(path: Path, line: int) -> str:
    return f"{path.relative_to(ROOT.parent)}:{line}"


def layer_violations(mods) -> list[str]:
    out = []
    for src, dst, path, line in imports(mods):
        a, b = unit(src), unit(dst)
        if a == b:
            continue
        if a not in RANK or b not in RANK:
            out.append(f"{where(path, line)}: {src} -> {dst}: unit {a if a not in RANK else b!r} is in no layer")
        elif RANK[b] >= RANK[a]:
            how = "same layer" if RANK[b] == RANK[a] else "a higher layer"
            out.append(f"{where(path, line)}: {src} ({a}) imports {dst} ({b}, {how})")
    return out


def cycles(edges: dict[str, dict[str, str]]) -> list[list[str]]:
    """Strongly connected components with more than one node (Tarjan), each as a node list."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def cycle_report(mods, key) -> list[str]:
    """Cycles of the import graph with nodes `key(module)`, each edge inside a cycle named by file:line."""
    edges: dict[str, dict[str, str]] = {}
    for src, dst, path, line in imports(mods):
        a, b = key(src), key(dst)
        if a != b:
            edges.setdefault(a, {}).setdefault(b, where(path, line))
    out = []
    for comp in cycles(edges):
        inside = [f"{a} -> {b} ({w})" for a in comp for b, w in edges.get(a, {}).items() if b in comp]
        out.append("cycle " + " / ".join(comp) + ": " + "; ".join(inside))
    return out


def test_every_unit_has_a_layer():
    units = {unit(m) for m in modules()} - {"extretarget"}
    assert units <= set(RANK), f"put these in LAYERS: {sorted(units - set(RANK))}"


def test_imports_point_down_the_layers():
    bad = layer_violations(modules())
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)


@pytest.mark.parametrize("level", ["module", "unit"])
def test_no_import_cycles(level):
    key = (lambda m: m) if level == "module" else unit
    bad = cycle_report(modules(), key)
    assert not bad, f"import cycles between {level}s:\n" + "\n".join(bad)


def test_the_check_can_fail(tmp_path):
    """The checker itself: a planted upward import and a planted cycle are both reported."""
    pkg = tmp_path / "extretarget"
    (pkg / "formats").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "formats" / "__init__.py").write_text("def f():\n    from ..primitives import REGISTRY\n")
    (pkg / "primitives").mkdir()
    (pkg / "primitives" / "__init__.py").write_text("from ..formats import f\n")
    global ROOT
    saved, ROOT = ROOT, pkg
    try:
        mods = modules()
        assert layer_violations(mods) == [
            "extretarget/formats/__init__.py:2: extretarget.formats (formats) imports "
            "extretarget.primitives (primitives, a higher layer)"]
        assert len(cycle_report(mods, unit)) == 1
    finally:
        ROOT = saved


def test_primitive_labels_are_the_registry():
    """formats validates primitive labels without importing the primitives (it sits below them)."""
    from extretarget.formats.models import PRIMITIVE_LABELS
    from extretarget.primitives import BUILT_IN

    assert tuple(BUILT_IN) == PRIMITIVE_LABELS


def test_primitives_never_step_a_backend():
    """A policy acts one tick at a time: only the executor advances a backend (no `.step(` call in
    extretarget/primitives/, comments and docstrings aside)."""
    import io
    import tokenize

    for path in sorted((ROOT / "primitives").rglob("*.py")):
        tokens = [t for t in tokenize.generate_tokens(io.StringIO(path.read_text()).readline)
                  if t.type not in (tokenize.COMMENT, tokenize.STRING, tokenize.NL, tokenize.NEWLINE)]
        for a, b, c in zip(tokens, tokens[1:], tokens[2:]):
            assert not (a.string == "." and b.string == "step" and c.string == "("), \
                f"{path.relative_to(ROOT.parent)}:{b.start[0]}: a primitive steps a backend"
