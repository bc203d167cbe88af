"""The built-in scenes, demos and policies, shipped as package data.

The repository keeps them at its top level (scenes/, demos/, policies/); setup.py maps those folders
into this package as `extretarget.examples_data.scenes`, `.demos` and `.policies`, so an editable
install reads the checkout's files and a wheel carries copies. Read them through `folder()`, never
through a path relative to this file's location.
"""

from __future__ import annotations

import shutil
from importlib.resources import files
from pathlib import Path

FOLDERS = ("scenes", "demos", "policies")


def folder(name: str) -> Path:
    """The installed folder `name` (one of FOLDERS) as a real directory.

    pip installs packages unzipped, so the resource is a filesystem path; a zipped install would need
    the files extracted first, which nothing here needs."""
    if name not in FOLDERS:
        raise ValueError(f"unknown examples folder {name!r} (available: {', '.join(FOLDERS)})")
    return Path(str(files(f"{__name__}.{name}")))


def _ignore(_dir: str, names: list[str]) -> set[str]:
    # the package markers of the mapping are not part of the examples
    return {n for n in names if n in ("__init__.py", "__pycache__")}


def copy_examples(dest: Path) -> list[Path]:
    """Copy scenes/ (with the suites in scenes/suites/), demos/ and policies/ into `dest`, keeping
    their layout so the suites' and demos' relative paths resolve; refuses to overwrite."""
    dest = Path(dest)
    if dest.exists() and not dest.is_dir():
        raise NotADirectoryError(f"{dest} is not a folder")
    targets = [dest / name for name in FOLDERS]
    existing = [t for t in targets if t.exists()]
    if existing:
        raise FileExistsError(f"{existing[0]} exists: choose an empty or new folder")
    for name, target in zip(FOLDERS, targets):
        shutil.copytree(folder(name), target, ignore=_ignore)
    return targets
