"""Suite files: which trials to run (demo, test scene, objects, trials per object, options).

A suite is a list of cells; a cell is one demo retargeted onto one test scene with one set of
options, run on each listed object `trials` times. `tables`, `comparisons` and `failure_analysis`
only say how `report show` lays the results out. Paths are relative to the suite file.

Every trial gets a key: the sha256 of canonical JSON of everything that determines its outcome
(contents of the demo, the demo's scene and the test scene, the object's catalogue entry, the options
and the seed). The runner skips trials whose key is already recorded, so editing a demo makes its
trials new ones while everything else resumes.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import AfterValidator, Field, ValidationInfo, field_validator, model_validator

from .. import formats
from ..families import Range, SceneFamily
from ..formats.catalogue import catalogue_entry, objects_of_class
from ..formats.loader import FormatError, field_path, locate, read_yaml, validate
from ..formats.models import FieldError, Strict
from . import paper

KEY_FORMAT = 1  # bump when the key's recipe changes, so old records are not mistaken for new ones
Name = Annotated[str, Field(pattern=r"^[A-Za-z0-9_.-]+$")]
NonNegative = Annotated[float, Field(ge=0)]
Noise = Annotated[list[NonNegative], Field(min_length=2, max_length=2)]


def _known_object(name: str) -> str:
    if name.startswith("class:"):   # every catalogue object of a class (expanded by the cell)
        if not objects_of_class(name.removeprefix("class:")):
            raise ValueError(f"no catalogue object of class {name.removeprefix('class:')!r}")
        return name
    catalogue_entry(name)  # raises with the list of known objects
    return name


class PerturbRanges(Strict):
    """Model error drawn per trial (uniform in each range, from the trial's seed): what the world is
    against what the scene file says (`backends.perturb.Perturbation`). Scales are factors (1 =
    none), each friction pair kind drawn on its own; size per box axis, m; wall dx m, dyaw deg."""

    friction: Range | None = None        # every pair kind (drawn separately), unless set per kind
    friction_ground: Range | None = None
    friction_wall: Range | None = None
    friction_obstacles: Range | None = None
    friction_fingers: Range | None = None
    mass: Range | None = None
    size: Range | None = None
    noise: Noise | None = None           # tracker noise [m, deg], replacing the cell's pose_noise
    latency: Range | None = None         # s
    drop: Range | None = None            # probability of a dropped tracker frame
    wall_dx: Range | None = None
    wall_dyaw_deg: Range | None = None

    def draw(self, rng) -> dict:
        """One trial's values (Perturbation.as_dict), every draw in a fixed order."""
        from ..backends.perturb import FRICTION_KINDS, Perturbation

        p = Perturbation()
        for kind in FRICTION_KINDS:
            r = getattr(self, f"friction_{kind}") or self.friction
            if r is not None:
                p = p.with_value(f"friction_{kind}", (float(r.draw(rng)),))
        if self.mass is not None:
            p = p.with_value("mass", (float(self.mass.draw(rng)),))
        if self.size is not None:
            p = p.with_value("size", tuple(float(v) for v in self.size.draw(rng, 3)))
        if self.noise is not None:
            p = p.with_value("noise", tuple(self.noise))
        for key in ("latency", "drop"):
            if getattr(self, key) is not None:
                p = p.with_value(key, (float(getattr(self, key).draw(rng)),))
        if self.wall_dx is not None or self.wall_dyaw_deg is not None:
            p = p.with_value("wall", tuple(float((r or Range()).draw(rng))
                                           for r in (self.wall_dx, self.wall_dyaw_deg)))
        return p.as_dict()


class Sweep(Strict):
    """Cells generated per base cell and level: the base cell's scenes (its seeds) under one
    perturbation at a few magnitudes, named `<cell>.<sweep>.<level>` (report: success curves)."""

    name: Name
    cells: Annotated[list[str], Field(min_length=1)]
    levels: Annotated[list[PerturbRanges], Field(min_length=1)]
    trials: Annotated[int, Field(ge=1)] = 1
    labels: list[str] | None = None      # the levels' names on the curve's axis


class Splits(Strict):
    """Disjoint ranges of trial indices [start, stop): tune on `tuning`, report `held_out`."""

    tuning: Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=2, max_length=2)]
    held_out: Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=2, max_length=2)]

    @model_validator(mode="after")
    def _disjoint(self):
        (a, b), (c, d) = self.tuning, self.held_out
        if a >= b or c >= d:
            raise ValueError("a split is [start, stop) with start < stop")
        if a < d and c < b:
            raise ValueError(f"tuning {self.tuning} and held_out {self.held_out} overlap")
        return self


ObjectName = Annotated[str, AfterValidator(_known_object)]


class CellSpec(Strict):
    name: Name
    label: str | None = None             # column header; default: the name
    demo: str
    scene: str
    objects: Annotated[list[ObjectName], Field(min_length=1)]
    trials: Annotated[int, Field(ge=1)] | None = None   # per object; default: the suite's
    retarget_x: bool = True              # false: the paper's ablation (goals from remap_x only)
    pose_noise: Noise | None = None      # perception noise [m, deg]; default: the suite's
    start_jitter: Noise | None = None    # seeded start placement [m, deg]; default: the suite's
    push: Literal["designed", "learned"] = "designed"
    push_policy: str | None = None       # the learned push's policy .npz; default: the shipped one
    paper: str | None = None             # key of the hardware counterpart in report.paper.CELLS
    # The cell whose trial seeds (hence start placements and noise) this one draws; default its
    # own. Two cells with the same seeds make a paired comparison (e.g. learned vs designed push).
    seeds: Name | None = None
    # The test scene drawn per trial from ranges about `scene` (families.SceneFamily), or the name
    # of one of the suite's `families`; and the model error drawn per trial (or a `perturbations` name).
    family: SceneFamily | Name | None = None
    perturb: PerturbRanges | Name | None = None

    @field_validator("demo", "scene", "push_policy")
    @classmethod
    def _path(cls, v: str, info: ValidationInfo):
        ctx = info.context or {}
        base = ctx.get("base_dir")
        path = Path(v) if Path(v).is_absolute() or base is None else Path(base) / v
        path = path.resolve()
        if ctx.get("check_files", True) and not path.is_file():
            raise ValueError(f"{info.field_name} file not found: {path}")
        return str(path)

    @field_validator("push_policy")
    @classmethod
    def _policy_needs_learned(cls, v, info: ValidationInfo):
        if v is not None and info.data.get("push") != "learned":
            raise ValueError("push_policy needs push: learned")
        return v

    @field_validator("objects")
    @classmethod
    def _objects(cls, v: list[str]):
        v = [o for name in v for o in (objects_of_class(name.removeprefix("class:"))
                                       if name.startswith("class:") else [name])]
        if len(set(v)) != len(v):
            raise ValueError("objects must not repeat")
        return v

    @field_validator("paper")
    @classmethod
    def _paper(cls, v):
        if v is not None and v not in paper.CELLS:
            raise ValueError(f"unknown paper cell {v!r} (known: {', '.join(paper.CELLS)})")
        return v


class TableSpec(Strict):
    name: Name
    title: str
    cells: Annotated[list[str], Field(min_length=1)]
    rows: Literal["objects", "cells"] = "objects"   # cells: one row per cell (e.g. per demo)


class Comparison(Strict):
    """Fisher exact test of cell `b` against cell `a` (e.g. an ablation against its full method)."""

    name: Name
    title: str | None = None
    a: str
    b: str


class Suite(Strict):
    name: Name
    description: str | None = None
    seed: Annotated[int, Field(ge=0)] = 0
    trials: Annotated[int, Field(ge=1)] = 5
    # Perception noise of every cell that sets none. At zero noise the simulation is deterministic
    # and the seed varies nothing, so the trials of an object are copies of one trial.
    pose_noise: Noise = Field(default_factory=lambda: [0.0, 0.0])
    # Placement of the object for each trial: up to [m, deg] from the scene's initial pose, drawn
    # from the trial's seed, as the paper's hardware trials each started from a new placement.
    start_jitter: Noise = Field(default_factory=lambda: [0.0, 0.0])
    cells: Annotated[list[CellSpec], Field(min_length=1)]
    tables: list[TableSpec] = Field(default_factory=list)
    comparisons: list[Comparison] = Field(default_factory=list)
    failure_analysis: list[str] | None = None      # cells whose failures are analysed; default all
    families: dict[Name, SceneFamily] = Field(default_factory=dict)
    perturbations: dict[Name, PerturbRanges] = Field(default_factory=dict)
    sweeps: list[Sweep] = Field(default_factory=list)
    splits: Splits | None = None

    @model_validator(mode="after")
    def _defaults(self):
        for i, c in enumerate(self.cells):
            for what, named in (("family", self.families), ("perturb", self.perturbations)):
                ref = getattr(c, what)
                if isinstance(ref, str):
                    if ref not in named:
                        raise FieldError(("cells", i, what), f"unknown {what} {ref!r} (defined: "
                                         f"{', '.join(named) or 'none'})")
                    setattr(c, what, named[ref])
        self._expand_sweeps()
        for c in self.cells:
            c.trials = c.trials or self.trials
            c.pose_noise = c.pose_noise if c.pose_noise is not None else list(self.pose_noise)
            c.start_jitter = c.start_jitter if c.start_jitter is not None else list(self.start_jitter)
            c.label = c.label or c.name
        return self

    def _expand_sweeps(self) -> None:
        names = [c.name for c in self.cells]
        for i, sw in enumerate(self.sweeps):
            if sw.labels is not None and len(sw.labels) != len(sw.levels):
                raise FieldError(("sweeps", i, "labels"), f"{len(sw.labels)} labels for {len(sw.levels)} levels")
            for j, base in enumerate(sw.cells):
                if base not in names:
                    raise FieldError(("sweeps", i, "cells", j), f"unknown cell {base!r}")
                b = self.cell(base)
                for k, level in enumerate(sw.levels):
                    label = sw.labels[k] if sw.labels else str(k + 1)
                    self.cells.append(b.model_copy(update={
                        "name": f"{base}.{sw.name}.{k + 1}", "label": f"{b.label or base}, {sw.name} {label}",
                        "seeds": b.seeds or base, "perturb": level, "trials": sw.trials, "paper": None}))

    def sweep_cells(self) -> dict[str, dict[str, list[str]]]:
        """sweep -> base cell -> its generated cells, level by level."""
        return {sw.name: {b: [f"{b}.{sw.name}.{k + 1}" for k in range(len(sw.levels))] for b in sw.cells}
                for sw in self.sweeps}

    def with_trials(self, n: int) -> "Suite":
        """The suite with at most `n` trials per object in every cell: the first n of each cell's
        trials (the same seeds and keys), e.g. a subset that fits the time available."""
        if n < 1:
            raise ValueError("--trials must be at least 1")
        cells = [c.model_copy(update={"trials": min(c.trials, n)}) for c in self.cells]
        return self.model_copy(update={"cells": cells})

    def with_pose_noise(self, noise) -> "Suite":
        """The suite with every cell's perception noise set to `noise` [m, deg]."""
        cells = [c.model_copy(update={"pose_noise": list(noise)}) for c in self.cells]
        return self.model_copy(update={"pose_noise": list(noise), "cells": cells})

    def with_push(self, push: str) -> "Suite":
        """The suite with every cell's push controller set to `push` (designed | learned, the
        shipped policy where a cell names none); the trials keep their seeds, so the run is paired
        with the suite's own."""
        from ..primitives.push import PUSH_KINDS

        if push not in PUSH_KINDS:
            raise ValueError(f"--push: {push!r} is not {' or '.join(PUSH_KINDS)}")
        cells = [c.model_copy(update={"push": push, "push_policy": c.push_policy if push == "learned" else None})
                 for c in self.cells]
        return self.model_copy(update={"cells": cells})

    def cell(self, name: str) -> CellSpec:
        return next(c for c in self.cells if c.name == name)


def _check_references(suite: Suite, node, path: Path) -> None:
    """Names that must refer to cells: errors at the line of the bad reference."""
    def bad(loc: tuple, message: str):
        p, line = locate(node, loc)
        raise FormatError(path, field_path(p), line, message)

    names = [c.name for c in suite.cells]
    for i, n in enumerate(names):
        if names.index(n) != i:
            bad(("cells", i, "name"), f"duplicate cell name {n!r}")
    known = f"(cells: {', '.join(names)})"
    for i, c in enumerate(suite.cells):
        if c.seeds is not None and c.seeds not in names:
            bad(("cells", i, "seeds"), f"unknown cell {c.seeds!r} {known}")
    for i, t in enumerate(suite.tables):
        for j, c in enumerate(t.cells):
            if c not in names:
                bad(("tables", i, "cells", j), f"unknown cell {c!r} {known}")
    for i, c in enumerate(suite.comparisons):
        for side in ("a", "b"):
            if getattr(c, side) not in names:
                bad(("comparisons", i, side), f"unknown cell {getattr(c, side)!r} {known}")
    for j, c in enumerate(suite.failure_analysis or []):
        if c not in names:
            bad(("failure_analysis", j), f"unknown cell {c!r} {known}")


def load_suite(path: str | Path, *, check_files: bool = True) -> Suite:
    """Parse and validate a suite file; bad input raises FormatError (file:line: field: message)."""
    path = Path(path)
    data, node = read_yaml(path)
    suite = validate(Suite, data, node, path,
                     {"base_dir": path.resolve().parent, "check_files": check_files})
    _check_references(suite, node, path)
    return suite


# ----------------------------------------------------------------------------------- trials
@dataclass(frozen=True)
class TrialSpec:
    """One trial: the arguments of the trial function plus where it sits in the suite."""

    key: str
    cell: str
    object: str
    index: int
    seed: int
    demo: str
    scene: str
    retarget_x: bool
    pose_noise: tuple[float, float]
    push: str
    start_jitter: tuple[float, float] = (0.0, 0.0)
    push_policy: str | None = None
    variant: dict | None = None          # the drawn scene-family member
    perturb: dict | None = None          # the drawn model error
    split: str | None = None
    workdir: str | None = None           # the trial's own directory, for trial functions that take one

    @property
    def name(self) -> str:
        """Unique within a suite (a split's indices are its own): the trial's work directory."""
        return f"{self.cell}-{self.object}-{self.index}"

    def as_dict(self) -> dict:
        return asdict(self)


def derive_seed(suite_seed: int, cell: str, obj: str, index: int) -> int:
    """A 31-bit seed from (suite seed, cell, object, index); sha256, not hash(), so it is stable."""
    digest = hashlib.sha256(f"{suite_seed}|{cell}|{obj}|{index}".encode()).digest()
    return int.from_bytes(digest[:4], "big") & 0x7FFF_FFFF


def canonical_json(data) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def trial_key(config: dict) -> str:
    return hashlib.sha256(canonical_json({"key_format": KEY_FORMAT, **config}).encode()).hexdigest()


def _sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@dataclass
class SuitePlan:
    suite: Suite
    trials: list[TrialSpec]
    primitives: dict[str, list[str]]   # cell -> the demo's primitive sequence
    backend: str = "sim"

    def layout(self) -> dict:
        """What `report show` needs besides the trial records (written to DIR/suite.json)."""
        return {
            "suite": self.suite.model_dump(mode="json"),
            "primitives": self.primitives,
            "trials": [{k: t.as_dict()[k] for k in ("key", "cell", "object", "index", "seed", "split")}
                       for t in self.trials],
            "sweeps": self.suite.sweep_cells(),
            "backend": self.backend,
        }


def plan_trials(suite: Suite, split: str | None = None, backend: str = "sim") -> SuitePlan:
    """Every trial of the suite, with seeds and keys.

    Loads each demo and scene once through formats, so a bad file fails here (FormatError) before any
    trial runs, and hashes the files' bytes for the keys. split: with the suite's `splits`, the
    range of trial indices (hence seeds) to run, "held_out" by default; without, indices from 0.
    Scene-family members and model errors are drawn here from each trial's seed, so they are part
    of its key and of what the trial function gets. backend: where the trials run (`report run
    --backend`); another engine is another outcome, so any but "sim" is part of the keys (a results
    directory never takes one backend's trial for the other's).
    """
    import numpy as np

    if suite.splits is None and split is not None:
        raise ValueError(f"--split {split}: suite {suite.name} defines no splits")
    if suite.splits is not None:
        split = split or "held_out"
        if split not in ("tuning", "held_out"):
            raise ValueError(f"--split must be tuning or held_out, not {split!r}")
        start, stop = getattr(suite.splits, split)
        for c in suite.cells:
            if c.trials > stop - start:
                raise ValueError(f"cell {c.name}: {c.trials} trials per object do not fit the "
                                 f"{split} split {[start, stop]}")
    else:
        start = 0
    demo_hash: dict[str, dict] = {}
    scene_hash: dict[str, str] = {}
    scenes: dict[str, formats.Scene] = {}
    policy_hash: dict[str, str] = {}
    primitives: dict[str, list[str]] = {}
    trials = []
    for cell in suite.cells:
        if cell.demo not in demo_hash:
            demo = formats.load_demo(cell.demo)
            demo_hash[cell.demo] = {"demo": _sha256(cell.demo), "demo_scene": _sha256(demo._scene_path),
                                    "primitives": list(demo.primitives)}
        if cell.scene not in scene_hash:
            scenes[cell.scene] = formats.load_scene(cell.scene)
            scene_hash[cell.scene] = _sha256(cell.scene)
        d = demo_hash[cell.demo]
        primitives[cell.name] = d["primitives"]
        policy = None
        if cell.push == "learned":
            from ..primitives.push_learned import DEFAULT_POLICY
            policy = cell.push_policy or str(DEFAULT_POLICY)
            if policy not in policy_hash:
                policy_hash[policy] = _sha256(policy)
        for obj in cell.objects:
            entry = catalogue_entry(obj).model_dump(mode="json", by_alias=True)
            for index in range(start, start + cell.trials):
                seed = derive_seed(suite.seed, cell.seeds or cell.name, obj, index)
                variant = perturb = None
                if cell.family is not None:      # streams apart from run_trial's [seed, 1]
                    variant = cell.family.draw(scenes[cell.scene].with_object(obj),
                                               np.random.default_rng([seed, 3]))
                if cell.perturb is not None:
                    perturb = cell.perturb.draw(np.random.default_rng([seed, 2]))
                config = {"demo": d["demo"], "demo_scene": d["demo_scene"],
                          "scene": scene_hash[cell.scene], "object": entry, "seed": seed,
                          "retarget_x": cell.retarget_x, "pose_noise": list(cell.pose_noise),
                          "push": cell.push}
                if any(cell.start_jitter):   # keys of earlier runs without jitter stay valid
                    config["start_jitter"] = list(cell.start_jitter)
                if cell.push == "learned":   # another policy file is another trial
                    config["push_policy"] = policy_hash[policy]
                if variant is not None:
                    config["variant"] = variant
                if perturb is not None:
                    config["perturb"] = perturb
                if backend != "sim":         # keys of the sim runs stay valid
                    config["backend"] = backend
                trials.append(TrialSpec(key=trial_key(config), cell=cell.name, object=obj,
                                        index=index, seed=seed, demo=cell.demo, scene=cell.scene,
                                        retarget_x=cell.retarget_x,
                                        pose_noise=tuple(cell.pose_noise), push=cell.push,
                                        start_jitter=tuple(cell.start_jitter), push_policy=policy,
                                        variant=variant, perturb=perturb, split=split))
    return SuitePlan(suite, trials, primitives, backend)
