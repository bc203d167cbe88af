"""YAML loading that keeps line numbers, and one-line errors naming file, field and line."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pydantic
import yaml


class FormatError(ValueError):
    """A bad input file: printed by the CLI as one line, exit code 2."""

    def __init__(self, file: str | Path, field: str, line: int | None, message: str):
        self.file, self.field, self.line, self.message = str(file), field, line, message
        where = self.file + (f":{line}" if line else "")
        super().__init__(f"{where}: {field + ': ' if field else ''}{message}")


def field_path(loc: tuple) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _child(node: yaml.Node | None, key: Any) -> yaml.Node | None:
    if isinstance(node, yaml.MappingNode) and isinstance(key, str):
        for k, v in node.value:
            if k.value == key:
                return v
    if isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
        return node.value[key]
    return None


def locate(node: yaml.Node | None, loc: tuple, missing: bool = False) -> tuple[tuple, int | None]:
    """The data path of a pydantic error location and its YAML line. pydantic puts union and
    discriminator tags into loc; they name no YAML node and are dropped. A missing key (the last
    part of loc) is named, on its parent's line."""
    path, line = [], (node.start_mark.line + 1) if node is not None else None
    for i, part in enumerate(loc):
        child = _child(node, part)
        if child is None:
            if missing and i == len(loc) - 1:
                path.append(part)
            continue
        node = child
        path.append(part)
        line = node.start_mark.line + 1
    return tuple(path), line


def _check_duplicate_keys(node: yaml.Node, file: Path, path: tuple = ()) -> None:
    if isinstance(node, yaml.MappingNode):
        seen = set()
        for k, v in node.value:
            if k.value in seen:
                raise FormatError(file, field_path(path + (k.value,)), k.start_mark.line + 1,
                                  "duplicate key")
            seen.add(k.value)
            _check_duplicate_keys(v, file, path + (k.value,))
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _check_duplicate_keys(v, file, path + (i,))


def read_text(path: str | Path) -> str:
    """A text file's contents; an unreadable file is a FormatError naming it."""
    path = Path(path)
    try:
        return path.read_text()
    except FileNotFoundError:
        raise FormatError(path, "", None, "no such file") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as e:
        raise FormatError(path, "", None, f"cannot read: {e.__class__.__name__}") from None


_SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def read_yaml(path: str | Path) -> tuple[Any, yaml.Node | None]:
    """Parse a YAML file safely: (data, node tree for line lookup)."""
    path = Path(path)
    text = read_text(path)
    try:
        # one parse (the node tree, then the data from it) with libyaml where PyYAML has it: a
        # demo's trajectory took ~0.2 s per load in pure Python, twice (issue 19)
        loader = _SafeLoader(text)
        try:
            node = loader.get_single_node()
            data = loader.construct_document(node) if node is not None else None
        finally:
            loader.dispose()
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise FormatError(path, "", mark.line + 1 if mark else None, f"invalid YAML: {problem}") from None
    if node is not None:
        _check_duplicate_keys(node, path)
    if not isinstance(data, dict):
        raise FormatError(path, "", 1, "expected a mapping at the top level"
                          + (" (the file is empty)" if data is None else ""))
    return data, node


def validate(model: type[pydantic.BaseModel], data: Any, node: yaml.Node | None, file: str | Path,
             context: dict | None = None):
    """Validate data against a model; the first error becomes a FormatError with its line."""
    try:
        return model.model_validate(data, context=context)
    except pydantic.ValidationError as e:
        err = e.errors(include_url=False)[0]
        loc = tuple(err["loc"]) + tuple(getattr((err.get("ctx") or {}).get("error"), "loc", ()))
        path, line = locate(node, loc, missing=err["type"] == "missing")
        msg = err["msg"]
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        raise FormatError(file, field_path(path), line, msg) from None


def load(model: type[pydantic.BaseModel], path: str | Path, context: dict | None = None):
    data, node = read_yaml(path)
    ctx = {"base_dir": Path(path).resolve().parent, "file": Path(path)}
    ctx.update(context or {})
    return validate(model, data, node, path, ctx)


def dump_yaml(data: dict, path: str | Path) -> None:
    """Write atomically: nothing half-written on failure."""
    path = Path(path)
    text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    if path.exists() and not path.is_file():     # a device or a pipe (-o /dev/null): never rename over it
        path.write_text(text)
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)
