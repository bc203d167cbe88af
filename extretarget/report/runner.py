"""Run a suite's trials in parallel (process pool or Ray), resumably.

Every finished trial is one line of DIR/trials.jsonl, written with a single append, flushed and
fsynced before the next is taken, so a SIGKILL loses at most the trials still running. A rerun skips
every key already in the file. Only the parent process writes the file, and a lock keeps two runners
out of one directory.

Worker processes live for the whole run and resolve the trial function once, so whatever the trial
function caches per process (a physics client, a loaded robot model) is built once per worker, not
once per trial. Trials of a cell are queued together so those caches see the same scene in a row.
"""

from __future__ import annotations

import fcntl
import importlib
import inspect
import json
import os
import time
import traceback
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field, replace
from multiprocessing import get_context
from pathlib import Path
from typing import NamedTuple

from rich.console import Console
from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn,
                           TimeRemainingColumn)

from ..formats import TrialResult
from .suite import SuitePlan, TrialSpec

DEFAULT_TRIAL_FN = "extretarget.execute:run_trial"
TRIALS_FILE = "trials.jsonl"
LAYOUT_FILE = "suite.json"
ERRORS_FILE = "errors.jsonl"
RUNS_FILE = "runs.jsonl"
WORK_DIR = "work"                 # OUT/work/<trial name>/: the files of trial functions that take a workdir
# One BLAS/OpenMP thread per worker: the workers are the parallelism.
THREAD_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}

TrialFn = Callable[..., TrialResult]


class Backend(NamedTuple):
    trial_fn: str
    workers: int | None           # default worker processes; None: one per CPU


#: `report run --backend`: PyBullet in the worker, or a robot-sim cell (a MuJoCo subprocess per
#: trial, driven through `--backend franka`; heavy enough that one at a time is the default).
BACKENDS = {"sim": Backend(DEFAULT_TRIAL_FN, None),
            "robot-sim": Backend("extretarget.robot_sim:suite_trial", 1)}


class RunnerError(RuntimeError):
    """The run could not go on (busy directory, dead worker, Ray missing); finished trials are kept."""


# ----------------------------------------------------------------------------------- records
def append_line(path: Path, record: dict) -> None:
    """Append one JSON line with a single write, then fsync: a kill leaves whole lines only."""
    data = (json.dumps(record, separators=(",", ":")) + "\n").encode()
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, data)
        os.fsync(fd)
    finally:
        os.close(fd)


def portable(record: dict, out: Path, keys: tuple[str, ...] = ("demo", "scene")) -> dict:
    """The record with its file paths (`keys`) relative to `out`, the directory of the file it
    goes into (FORMATS.md: a path inside a file is relative to that file), so a results directory
    committed inside the tree reruns from any clone of it."""
    base = Path(out).resolve()
    return {**record, **{k: os.path.relpath(Path(record[k]).resolve(), base)
                         for k in keys if record.get(k)}}


def read_records(path: Path, *, repair: bool = False) -> tuple[list[dict], int]:
    """The JSON records of a .jsonl file, and how many whole lines were unreadable.

    Text after the last newline is a torn line (a kill mid-write) and is ignored; with repair=True
    the file is truncated to its last whole line so the next append starts clean. The trial it held
    is simply run again.
    """
    if not path.exists():
        return [], 0
    raw = path.read_bytes()
    end = raw.rfind(b"\n") + 1
    records, bad = [], 0
    for line in raw[:end].splitlines():
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except ValueError:
            rec = None
        if isinstance(rec, dict):
            records.append(rec)
        else:
            bad += 1
    if repair and end < len(raw):
        with open(path, "r+b") as f:
            f.truncate(end)
            f.flush()
            os.fsync(f.fileno())
    return records, bad


def write_json_atomic(path: Path, data) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1) + "\n")
    tmp.replace(path)


# ----------------------------------------------------------------------------------- trial side
def resolve_trial_fn(trial_fn: str | TrialFn) -> TrialFn:
    """A callable, or "module:function" imported here (lazily: the default needs the simulator)."""
    if callable(trial_fn):
        return trial_fn
    module, _, name = trial_fn.partition(":")
    if not name:
        raise ValueError(f"trial function must be given as module:function, not {trial_fn!r}")
    try:
        fn = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as e:
        raise ValueError(f"cannot import trial function {trial_fn}: {e}") from None
    if not callable(fn):
        raise ValueError(f"trial function {trial_fn} is not callable")
    return fn


def execute_trial(fn: TrialFn, spec: TrialSpec | dict) -> dict:
    """Run one trial; the record to store, or {"error": ...} if the trial function raised.

    Exceptions are data here, not failures of the manipulation: they are reported and not stored, so a
    rerun tries the trial again.
    """
    spec = spec if isinstance(spec, TrialSpec) else TrialSpec(**spec)
    t0 = time.perf_counter()
    try:
        result = fn(Path(spec.demo), Path(spec.scene), object=spec.object, seed=spec.seed,
                    retarget_x=spec.retarget_x, pose_noise=tuple(spec.pose_noise), push=spec.push,
                    **({"start_jitter": tuple(spec.start_jitter)} if any(spec.start_jitter) else {}),
                    **({"push_policy": Path(spec.push_policy)} if spec.push_policy else {}),
                    **({"variant": spec.variant} if spec.variant else {}),
                    **({"perturb": spec.perturb} if spec.perturb else {}),
                    **({"workdir": Path(spec.workdir)} if spec.workdir else {}))
        result = result if isinstance(result, TrialResult) else TrialResult.model_validate(result)
    except Exception as e:  # any bug in a trial must not take the other trials down
        return {"key": spec.key, "error": f"{type(e).__name__}: {e}".splitlines()[0],
                "traceback": traceback.format_exc()}
    update = {"key": spec.key, "task": spec.cell, "split": spec.split}
    if not result.wall_time:
        update["wall_time"] = time.perf_counter() - t0
    return result.model_copy(update=update).model_dump(mode="json")


_WORKER_FN: dict[str, TrialFn] = {}  # per process: the resolved trial function, resolved once


def _init_worker(trial_fn) -> None:
    import signal
    from ..console import import_pybullet_quietly

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the runner's to handle
    _die_with_parent()
    import_pybullet_quietly()
    _WORKER_FN["fn"] = resolve_trial_fn(trial_fn)


def _die_with_parent() -> None:
    """Linux: SIGKILL this worker when the runner dies, so a killed run leaves no orphans behind."""
    try:
        import ctypes
        import signal
        PR_SET_PDEATHSIG = 1
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):
        pass  # not Linux: orphans exit when their task queue closes


def _pool_task(spec: dict) -> dict:
    return execute_trial(_WORKER_FN["fn"], spec)


def _ray_task(spec: dict, trial_fn) -> dict:
    # Ray reuses worker processes across tasks, so this resolves once per worker too.
    if "fn" not in _WORKER_FN:
        _WORKER_FN["fn"] = resolve_trial_fn(trial_fn)
    return execute_trial(_WORKER_FN["fn"], spec)


# ----------------------------------------------------------------------------------- executors
def _serial(todo: list[TrialSpec], trial_fn, workers: int, address) -> Iterator[tuple[TrialSpec, dict]]:
    fn = resolve_trial_fn(trial_fn)
    for spec in todo:
        yield spec, execute_trial(fn, spec)


def _pool(todo: list[TrialSpec], trial_fn, workers: int, address) -> Iterator[tuple[TrialSpec, dict]]:
    for k, v in THREAD_ENV.items():  # inherited by the spawned workers
        os.environ.setdefault(k, v)
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"),
                               initializer=_init_worker, initargs=(trial_fn,))
    pending = {pool.submit(_pool_task, spec.as_dict()): spec for spec in todo}
    try:
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                yield pending.pop(fut), fut.result()
    except BrokenProcessPool:
        raise RunnerError("a worker process died (crash or out of memory); finished trials are "
                          "saved, rerun the same command to resume") from None
    finally:
        # Interrupted (Ctrl-C, an error, the consumer gone): drop queued trials and stop the running
        # ones now rather than after they finish. Python < 3.14 has no pool.terminate_workers().
        workers_left = list((pool._processes or {}).values()) if pending else []
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in workers_left:
            proc.terminate()


def _ray(todo: list[TrialSpec], trial_fn, workers: int, address) -> Iterator[tuple[TrialSpec, dict]]:
    try:
        import ray
    except ImportError:
        raise RunnerError("--ray needs Ray: pip install 'extretarget[ray]'") from None
    started = not ray.is_initialized()
    if started:
        if address in (None, "local"):   # "local": a new instance, never a cluster the machine has
            ray.init(address="local", num_cpus=workers, include_dashboard=False, log_to_driver=False,
                     runtime_env={"env_vars": THREAD_ENV})
        else:
            ray.init(address=address, log_to_driver=False)
    pending: dict = {}
    try:
        task = ray.remote(num_cpus=1)(_ray_task)
        fn_ref = ray.put(trial_fn)
        pending = {task.remote(spec.as_dict(), fn_ref): spec for spec in todo}
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                spec = pending.pop(ref)
                try:
                    outcome = ray.get(ref)
                except ray.exceptions.RayError as e:  # the worker died even after Ray's retries
                    outcome = {"key": spec.key, "error": f"{type(e).__name__}: {e}".splitlines()[0],
                               "traceback": str(e)}
                yield spec, outcome
    finally:
        if started:
            ray.shutdown()
        else:  # someone else's instance or cluster: take back what this run queued
            for ref in pending:
                ray.cancel(ref, force=True)


def executor(use_ray: bool, workers: int, in_process: bool = True):
    """The executor generator of a run: `(todo, trial_fn, workers, address)` -> (spec, outcome) as
    trials finish; closing it early (a consumer's break) stops the trials still running. One
    worker runs in this process unless in_process is false."""
    return _ray if use_ray else (_pool if workers > 1 or not in_process else _serial)


# ----------------------------------------------------------------------------------- the run
@dataclass
class RunSummary:
    planned: int
    already_done: int
    ran: int = 0
    successes: int = 0
    errors: list[dict] = field(default_factory=list)
    elapsed_s: float = 0.0


def code_version() -> str | None:
    """The git commit of the package checkout (+"-dirty" with local changes), if it is one.

    Not part of the trial keys (every commit would rerun everything); recorded per run so results
    from different code can be told apart."""
    import subprocess
    package = Path(__file__).resolve().parents[1]

    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(package), *args], capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()
    try:
        # an installed wheel may sit inside some other repository (a venv in a project): only a
        # checkout whose extretarget/ is this package counts
        if Path(git("rev-parse", "--show-toplevel"), "extretarget").resolve() != package:
            return None
        head = git("rev-parse", "--short=12", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("-dirty" if dirty else "")


def _lock(out: Path):
    f = open(out / ".lock", "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.close()
        raise RunnerError(f"another run is writing to {out}") from None
    return f


def _write_layout(out: Path, plan: SuitePlan) -> None:
    path = out / LAYOUT_FILE
    if path.exists():
        try:
            old_layout = json.loads(path.read_text())
            old, old_backend = old_layout["suite"]["name"], old_layout.get("backend", "sim")
        except (ValueError, KeyError, TypeError, AttributeError):
            old = old_backend = None
        if old is not None and old != plan.suite.name:
            raise RunnerError(f"{out} holds results of suite {old!r}, not {plan.suite.name!r}: "
                              f"use another --out")
        if old_backend is not None and old_backend != plan.backend:
            raise RunnerError(f"{out} holds results of backend {old_backend!r}, not {plan.backend!r}: "
                              f"use another --out")
    layout = plan.layout()
    # the cells' files relative to OUT, as in the trial records (`portable`)
    layout["suite"]["cells"] = [portable(c, out, ("demo", "scene", "push_policy"))
                                for c in layout["suite"]["cells"]]
    write_json_atomic(path, layout)


def run_suite(plan: SuitePlan, out: str | Path, *, workers: int = 2,
              trial_fn: str | TrialFn = DEFAULT_TRIAL_FN, ray_address: str | None = None,
              use_ray: bool = False, only: list[str] | None = None,
              console: Console | None = None, progress: bool = True) -> RunSummary:
    """Run every trial of `plan` not yet in OUT/trials.jsonl; return what happened.

    workers: parallel processes (1 = in this process). use_ray: run as Ray tasks, on a new local
    instance with `workers` CPUs (ray_address None or "local") or on the cluster at ray_address.
    only: restrict to these cells. The trial function is called as
    fn(demo, scene, object=, seed=, retarget_x=, pose_noise=, push=[, start_jitter=][, push_policy=]
       [, variant=][, perturb=]) -> TrialResult
    (start_jitter, variant, perturb only when the cell sets them; workdir=OUT/work/<trial name>
    when the function takes a `workdir`); when given as a callable (not "module:function") it
    must be picklable for workers > 1.
    """
    if workers < 1:
        raise ValueError("workers must be at least 1")
    names = [c.name for c in plan.suite.cells]
    for c in only or []:
        if c not in names:
            raise ValueError(f"unknown cell {c!r} (cells: {', '.join(names)})")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    console = console or Console(stderr=True)
    lock = _lock(out)
    try:
        records, _ = read_records(out / TRIALS_FILE, repair=True)
        by_key = {r["key"]: r for r in records if r.get("key")}
        _write_layout(out, plan)
        selected = [t for t in plan.trials if not only or t.cell in only]
        todo = [t for t in selected if t.key not in by_key]
        if "workdir" in inspect.signature(resolve_trial_fn(trial_fn)).parameters:
            todo = [replace(t, workdir=str(out.resolve() / WORK_DIR / t.name)) for t in todo]
        summary = RunSummary(planned=len(selected), already_done=len(selected) - len(todo))
        successes = sum(bool(by_key[t.key].get("success")) for t in selected if t.key in by_key)
        if not todo:
            return summary
        backend = executor(use_ray, workers)
        t0 = time.perf_counter()
        code = code_version()
        columns = [TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TextColumn("success {task.fields[ok]}/{task.completed:.0f}"),
                   TextColumn("errors {task.fields[err]}"), TimeElapsedColumn(),
                   TextColumn("eta"), TimeRemainingColumn()]
        with Progress(*columns, console=console, disable=not progress, transient=False) as bar:
            task = bar.add_task(plan.suite.name, total=len(selected), completed=summary.already_done,
                                ok=successes, err=0)
            try:
                for spec, outcome in backend(todo, trial_fn, workers, ray_address):
                    if "error" in outcome:
                        summary.errors.append({"cell": spec.cell, "object": spec.object,
                                               "seed": spec.seed, **outcome})
                        append_line(out / ERRORS_FILE, summary.errors[-1])
                    else:
                        append_line(out / TRIALS_FILE, portable(outcome, out))
                        summary.ran += 1
                        summary.successes += bool(outcome["success"])
                        successes += bool(outcome["success"])
                    bar.update(task, advance=1, ok=successes, err=len(summary.errors))
            finally:
                summary.elapsed_s = time.perf_counter() - t0
                append_line(out / RUNS_FILE, {
                    "suite": plan.suite.name, "started": time.time() - summary.elapsed_s,
                    "elapsed_s": round(summary.elapsed_s, 3), "workers": workers,
                    "ray": (ray_address or "local") if use_ray else None, "code": code,
                    "ran": summary.ran,
                    "errors": len(summary.errors), "complete": summary.ran + len(summary.errors) == len(todo)})
        return summary
    finally:
        lock.close()
