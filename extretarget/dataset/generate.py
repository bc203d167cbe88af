"""`extretarget generate`: trials of one suite cell on its drawn scenes until N successful episodes
(or a trial budget), kept as a LeRobot v3.0 dataset; and the open-loop replay of an episode.

Resumable like `report run` (report/runner.py; its workers, Ray support and record format): each
trial writes its episode directory DIR/episodes/<object>-<seed>/ (frames, full-rate trace, camera
clips; written to a temporary name and renamed, so it is whole or absent), then the parent appends
the trial's record to DIR/trials.jsonl (one fsynced line). A rerun skips every recorded key, and
writes the dataset files anew from every kept episode. A trial killed before its record is run
again and rewrites the same directory: nothing lost, nothing repeated.

A trial's seed fixes everything drawn in it (scene variant, model error, tracker noise), so the
episode directory of an (object, seed) pair is that trial's whatever run made it.
"""

from __future__ import annotations

import functools
import json
import math
import os
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from .. import geometry
from ..execute import Executor
from ..formats import Scene, TrialResult
from ..report import runner
from ..report.suite import load_suite, plan_trials
from ..trace import Trace, load_trace
from .cameras import Cameras
from .frames import check_fps, episode_frames
from .lerobot import EPISODE_FILE, FRAMES_FILE, TRACE_FILE, write_dataset

EPISODES_DIR = "episodes"
CONFIG_FILE = "generate.json"


@dataclass(frozen=True)
class Recording:
    """What every trial of a run records besides its result (picklable: it travels to workers)."""

    out: str
    fps: int = 10
    cameras: tuple[str, ...] = ()
    image_size: tuple[int, int] = (128, 128)


def episode_dir(out: str | Path, obj: str, seed: int) -> Path:
    return Path(out) / EPISODES_DIR / f"{obj}-{seed}"


def record_episode(demo, scene, *, recording: Recording, **trial) -> TrialResult:
    """A trial function for the runner: `run_trial` with a trace (and cameras), its episode saved."""
    from ..execute import run_trial

    trace = Trace()
    cams = Cameras(recording.cameras, recording.fps, recording.image_size) if recording.cameras else None

    def attach(backend) -> None:
        # what the executor's header (execute.trace_header) leaves out and a replay needs to
        # rebuild the same world; the control period the frames are taken at
        trace.meta.update(control_dt=backend.control_dt, perturb=None if backend.perturb.nominal else
                          backend.perturb.as_dict(), pose_noise=[backend.pose_noise[0],
                                                                 math.degrees(backend.pose_noise[1])])
        if cams is not None:
            cams.attach(backend)

    result = run_trial(demo, scene, trace=trace, attach=attach, **trial)
    if len(trace):      # an infeasible plan never moves the robot: no frames to keep
        save_episode(episode_dir(recording.out, result.object, result.seed), trace, result, recording.fps, cams)
    return result


def save_episode(directory: Path, trace: Trace, result: TrialResult, fps: int, cams: Cameras | None) -> None:
    """Frames, the full-rate trace, camera clips and the episode's fields, written whole or not at all."""
    tmp = directory.with_name(directory.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    frames = episode_frames(trace, fps)
    np.savez(tmp / FRAMES_FILE, **frames)
    trace.save(tmp / TRACE_FILE)
    if cams is not None:
        stats = cams.save(tmp, len(frames["t"]))
        (tmp / "image_stats.json").write_text(json.dumps(stats))
    c = trace.columns()
    m = trace.meta
    episode = {"object": result.object, "seed": result.seed, "success": result.success,
               "failure_reason": result.failure_reason, "failed_primitive": result.failed_primitive,
               "demo": result.task, "primitives": m["primitives"], "scene": m["scene"], "perturb": m["perturb"],
               "goals": m["goals"], "contacts": m["contacts"],
               "final_object_pose": np.concatenate([c["true_obj_xyz"][-1], c["true_obj_quat_xyzw"][-1]]).tolist()}
    (tmp / EPISODE_FILE).write_text(json.dumps(episode))
    shutil.rmtree(directory, ignore_errors=True)
    tmp.rename(directory)


# ----------------------------------------------------------------------------------- the run
@dataclass
class GenerateSummary:
    episodes: int                 # in the dataset
    successes: int                # successful trials recorded (the dataset keeps up to N)
    trials: int                   # trials recorded
    ran: int = 0                  # of them, run by this call
    errors: list[dict] = field(default_factory=list)
    elapsed_s: float = 0.0
    complete: bool = False        # N successes reached


def plan_cell(suite_path, cell: str, budget: int, seed: int | None = None, split: str | None = None):
    """The first `budget` trials of `cell` (its drawn scenes and model errors, as `report run`
    draws them), interleaved over its objects: trial index 0 of every object, then index 1..."""
    suite = load_suite(suite_path)
    names = [c.name for c in suite.cells]
    if cell not in names:
        raise ValueError(f"--cell {cell!r}: not a cell of suite {suite.name} (cells: {', '.join(names)})")
    spec = suite.cell(cell)
    if seed is not None:
        if seed < 0:
            raise ValueError(f"--seed {seed}: must be non-negative")
        suite = suite.model_copy(update={"seed": seed})
    room = None
    if suite.splits is not None:
        lo, hi = getattr(suite.splits, split or "held_out", (0, 0))
        room = hi - lo
    per_object = math.ceil(budget / len(spec.objects))
    if room is not None and per_object > room:
        raise ValueError(f"--max-trials {budget}: cell {cell} has {room} trial seeds per object in its "
                         f"split ({room * len(spec.objects)} in all)")
    suite = suite.model_copy(update={"cells": [spec.model_copy(update={"trials": per_object})]})
    plan = plan_trials(suite, split)
    order = {o: i for i, o in enumerate(spec.objects)}
    plan.trials.sort(key=lambda t: (t.index, order[t.object]))
    del plan.trials[budget:]
    return plan


def generate(suite_path, cell: str, episodes: int, out, *, fps: int = 10, cameras=(),
             image_size=(128, 128), workers: int = 2, use_ray: bool = False, ray_address: str | None = None,
             keep_failed: bool = False, seed: int | None = None, max_trials: int | None = None,
             split: str | None = None, console=None, progress: bool = True) -> GenerateSummary:
    """Run trials of `cell` until `episodes` successes are recorded in OUT (or `max_trials`,
    default 3N + 10, have run), then write the dataset (`write_dataset`) from what OUT holds."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    if episodes < 1:
        raise ValueError(f"--episodes {episodes}: must be at least 1")
    if workers < 1:
        raise ValueError(f"--workers {workers}: must be at least 1")
    from ..backends.sim import Physics

    physics = Physics()
    check_fps(fps, physics.substeps * physics.dt)     # the sim's control period, before any trial
    budget = max_trials if max_trials is not None else 3 * episodes + 10
    if budget < episodes:
        raise ValueError(f"--max-trials {budget}: fewer than the {episodes} episodes asked for")
    plan = plan_cell(suite_path, cell, budget, seed, split)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    recording = Recording(str(out.resolve()), fps, tuple(cameras), tuple(image_size))
    config = {"suite": plan.suite.name, "cell": cell, "seed": plan.suite.seed, "fps": fps,
              "cameras": list(cameras), "image_size": list(image_size)}
    console = console or Console(stderr=True)
    lock = runner._lock(out)
    try:
        _check_config(out, config)
        for stale in (out / EPISODES_DIR).glob("*.tmp"):   # a killed run's half-written episodes
            shutil.rmtree(stale, ignore_errors=True)
        records, _ = runner.read_records(out / runner.TRIALS_FILE, repair=True)
        planned = {t.key for t in plan.trials}
        done = {r["key"]: r for r in records if r.get("key") in planned}
        successes = sum(bool(r["success"]) for r in done.values())
        summary = GenerateSummary(episodes=0, successes=successes, trials=len(done))
        todo = [t for t in plan.trials if t.key not in done]
        t0 = time.perf_counter()
        if successes < episodes and todo:
            fn = functools.partial(record_episode, recording=recording)
            # worker processes even for one worker: their one-thread BLAS is what replay() runs with
            run = runner.executor(use_ray, workers, in_process=False)
            with Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                          TextColumn("{task.completed:.0f}/{task.total:.0f} episodes, "
                                     "{task.fields[trials]} trials, errors {task.fields[err]}"),
                          TimeElapsedColumn(), console=console, disable=not progress) as bar:
                task = bar.add_task(f"{plan.suite.name}/{cell}", total=episodes, completed=successes,
                                    trials=len(done), err=0)
                for spec, outcome in run(todo, fn, workers, ray_address):
                    if "error" in outcome:
                        summary.errors.append({"object": spec.object, "seed": spec.seed, **outcome})
                        runner.append_line(out / runner.ERRORS_FILE, summary.errors[-1])
                    else:
                        runner.append_line(out / runner.TRIALS_FILE, runner.portable(outcome, out))
                        done[spec.key] = outcome
                        summary.ran += 1
                        summary.successes += bool(outcome["success"])
                    summary.trials = len(done)
                    bar.update(task, completed=summary.successes, trials=summary.trials, err=len(summary.errors))
                    if summary.successes >= episodes:
                        break           # the executor's cleanup stops the trials still running
        summary.elapsed_s = time.perf_counter() - t0
        summary.complete = summary.successes >= episodes
        kept = _kept(plan, done, episodes, keep_failed, out)
        if kept:
            write_dataset(out, kept, fps=fps, cameras=cameras, image_size=image_size)
        summary.episodes = len(kept)
        return summary
    finally:
        lock.close()


def _check_config(out: Path, config: dict) -> None:
    """One dataset, one recording setup: a rerun with other cameras or fps would mix episodes."""
    path = out / CONFIG_FILE
    if path.exists():
        old = json.loads(path.read_text())
        diff = [k for k in config if old.get(k) != config[k]]
        if diff:
            raise ValueError(f"{out} holds a dataset of {', '.join(f'{k}={old.get(k)}' for k in diff)}: "
                             f"use another --out, or the same options")
    else:
        runner.write_json_atomic(path, config)


def _kept(plan, done: dict, episodes: int, keep_failed: bool, out: Path) -> list[tuple[Path, dict]]:
    """The dataset's episodes in plan order: the first `episodes` successes and, with keep_failed,
    the failures among the trials before the last of them (failures of infeasible plans have no
    frames and are left out)."""
    kept, ok = [], 0
    for t in plan.trials:
        r = done.get(t.key)
        if r is None or ok >= episodes:
            continue
        d = episode_dir(out, t.object, t.seed)
        if not (d / EPISODE_FILE).exists() or not (r["success"] or keep_failed):
            continue
        ok += bool(r["success"])
        kept.append((d, {"key": t.key, "trial_index": t.index}))
    return kept


# ----------------------------------------------------------------------------------- replay
@dataclass
class ReplayResult:
    episode: int
    recorded: np.ndarray          # the episode's final true object pose: xyz, quat xyzw (W)
    replayed: np.ndarray
    pos_err: float                # m
    rot_err_deg: float
    ticks: int


def episode_row(root, k: int) -> dict:
    """Row k of the dataset's episodes table (meta/episodes/...)."""
    from ..extras import import_extra

    pq = import_extra("pyarrow.parquet", "dataset", "reading a dataset")
    root = Path(root)
    files = sorted((root / "meta" / "episodes").glob("chunk-*/file-*.parquet"))
    if not files:
        raise ValueError(f"{root}: not a dataset (no meta/episodes/chunk-*/file-*.parquet)")
    for f in files:
        table = pq.read_table(f)
        idx = table.column("episode_index").to_pylist()
        if k in idx:
            return {name: table.column(name)[idx.index(k)].as_py() for name in table.column_names}
    raise ValueError(f"{root}: no episode {k} (episodes: {sum(pq.read_metadata(f).num_rows for f in files)})")


def replay(root, episodes: list[int]) -> list[ReplayResult]:
    """Each episode's recorded commands (the full-rate trace: Cartesian or joint target with its
    stiffness and posture, gripper width and force, per tick) sent open loop to a fresh simulated
    world of its recorded scene, model error and seed; the final object pose against the recorded.

    Run in a worker process with the runner's one-thread BLAS settings, as the episodes were
    recorded (`generate` always runs its trials in such workers): LAPACK with two threads sums in
    another order, and a grasp amplifies the 16th digit to centimetres."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    for k, v in runner.THREAD_ENV.items():      # inherited by the spawned worker
        os.environ.setdefault(k, v)
    with ProcessPoolExecutor(1, mp_context=get_context("spawn"), initializer=runner._init_worker,
                             initargs=(runner.DEFAULT_TRIAL_FN,)) as pool:
        return list(pool.map(functools.partial(replay_episode, root), episodes))


def replay_episode(root, k: int) -> ReplayResult:
    """`replay` of episode k in this process."""
    row = episode_row(root, k)
    trace = load_trace(Path(root) / row["extretarget/trace"])
    c = trace.columns()
    recorded = np.concatenate([c["true_obj_xyz"][-1], c["true_obj_quat_xyzw"][-1]])
    replayed = replay_trace(trace)
    X_r, X_p = geometry.se3(recorded[:3], recorded[3:]), geometry.se3(replayed[:3], replayed[3:])
    return ReplayResult(k, recorded, replayed, float(np.linalg.norm(X_r.translation - X_p.translation)),
                        math.degrees(geometry.rotation_angle(X_r.rotation, X_p.rotation)), len(trace))


def replay_trace(trace: Trace) -> np.ndarray:
    """The true object pose (xyz, quat xyzw in W) at the trace's last row when its commands are
    replayed open loop in the world its header describes."""
    from ..backends.perturb import Perturbation
    from ..backends.sim import SimBackend

    m = trace.meta
    scene = Scene.model_validate(m["scene"])
    c = trace.columns()
    perturb = Perturbation.from_dict(m["perturb"]) if m.get("perturb") else None
    with SimBackend(scene, seed=m["seed"], pose_noise=tuple(m["pose_noise"]), perturb=perturb,
                    visuals=False) as world:
        ex = Executor(world)
        ex.drive(_replay(ex.io, c))
        # the last row's true pose is the state before its tick: the rows before it replayed
        return np.concatenate(geometry.xyz_quat(world.object_pose()))


def _replay(io, c: dict):
    """The motion coroutine of a replay: each row but the last sends its tick's commands, then the
    executor steps."""
    gripper = None
    for i in range(len(c["t"]) - 1):
        _command(io, c, i)
        g = (float(c["cmd_width"][i]), float(c["cmd_force"][i]))
        if g != gripper and not math.isnan(g[0]):    # NaN: no gripper command yet
            io.command_gripper(*g)
            gripper = g
        yield


def _command(io, c: dict, i: int) -> None:
    """Tick i's arm command, sent as the executor sent it: only on ticks that sent one (cmd_kind
    "hold": the law keeps its target), with the stiffness and posture it was given (the trace's
    optional cmd_stiffness, cmd_q_null, cmd_R; without them the backend's own and the target's
    quaternion)."""
    kind = c["cmd_kind"][i]
    if kind == "hold":
        return
    k = c["cmd_stiffness"][i] if "cmd_stiffness" in c else np.full(7, np.nan)
    given = not np.isnan(k).all()
    if kind == "joint":
        io.command_joint(c["cmd_q"][i], stiffness=k[:7] if given else None)
        return
    R = c["cmd_R"][i] if "cmd_R" in c else None
    X = (geometry.se3(c["cmd_xyz"][i], c["cmd_quat_xyzw"][i]) if R is None or np.isnan(R).any()
         else pin.SE3(R.reshape(3, 3), c["cmd_xyz"][i]))
    q_null = c["cmd_q_null"][i] if "cmd_q_null" in c else None
    io.command_cartesian(X, stiffness=k[:6] if given else None,
                            q_null=None if q_null is None or np.isnan(q_null).any() else q_null)
