"""Train the push policy: PPO over push envs in worker processes, for a wall-clock budget.

    extretarget train-push --minutes 60 --seed 0 --workers 2 -o policies/push.npz

Each worker process steps `envs_per_worker` envs; the main process batches the policy (torch, one
thread per process: more threads starved the workers in the probe) and runs the PPO updates.
Every `eval_every` minutes of training the deterministic policy runs on 100 validation tasks (which
pick the shipped checkpoint) and on the 200 fixed held-out tasks (the learning curve; never used
for selection), both with the training effector; evaluation time is not counted as training time.
`init` continues from a checkpoint (e.g. a fingertip run, fine-tuned on the hand): inputs the
checkpoint lacks (the hand's yaw) start with zero weights, so the policy starts as it was. Outputs, next to `-o`:
    push.npz / push.json          the best-on-validation policy and its metadata
    push_train/progress.csv       one row per PPO update
    push_train/curve.csv          held-out success vs minutes of training
    push_train/checkpoint.pt      the latest model, optimiser and statistics (weights only)
    push_curve.png                the learning curve
"""

from __future__ import annotations

import csv
import json
import multiprocessing as mp
import os
import platform
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .env import (ACT_DIM, CONTROL_HZ, EFFECTORS, EPISODE_STEPS, MAX_SPEED, OBS_NAMES, OPEN_X_MAX, POS_TOL, ROT_TOL,
                  obs_names)
from .rollout import heldout_set, make_env, run_episode, summarise

VALIDATION_SEED = 20_000
HELDOUT_SEED = 10_000


# ----------------------------------------------------------------------------------- workers
def _worker(conn, seed: int, n_envs: int, effector: str, task_space: dict) -> None:
    """Envs of `make_env(effector, seed, **task_space)`; evaluations on held-out tasks of the same
    space (but the start distance: the held-out tasks' is fixed)."""
    os.environ["OMP_NUM_THREADS"] = "1"
    envs = [make_env(effector, seed * 1000 + i, **task_space) for i in range(n_envs)]
    eval_env = make_env(effector, seed, **{k: v for k, v in task_space.items() if k != "max_dist"})
    obstacles, open_x_max = task_space.get("obstacles", False), task_space.get("open_x_max", OPEN_X_MAX)
    wall_x = task_space.get("wall_x")
    tasks = {}
    try:
        while True:
            cmd, arg = conn.recv()
            if cmd == "reset":
                conn.send(np.stack([e.reset() for e in envs]))
            elif cmd == "step":
                out = []
                for e, a in zip(envs, arg):
                    o, r, term, trunc, info = e.step(a)
                    final = o if trunc else None
                    done = term or trunc
                    if done:
                        o = e.reset()
                    out.append((o, r, term, trunc, final, info["success"] if done else None))
                conn.send(out)
            elif cmd == "eval":
                from ..primitives.push_policy import PushNetwork
                weights, mean, var, seed_, n, part, parts = arg
                key = (seed_, n)
                if key not in tasks:
                    tasks[key] = heldout_set(effector, n, seed_, obstacles=obstacles, open_x_max=open_x_max,
                                             wall_x=wall_x)[part::parts]
                policy = PushNetwork(weights, mean, var)
                conn.send([run_episode(eval_env, policy, t) for t in tasks[key]])
            elif cmd == "close":
                break
    finally:
        for e in envs + [eval_env]:
            e.close()
        conn.close()


class VecEnv:
    def __init__(self, workers: int, envs_per_worker: int, seed: int, effector: str = "fingertip",
                 task_space: dict | None = None):
        ctx = mp.get_context("spawn")
        self.pipes, self.procs = [], []
        for w in range(workers):
            a, b = ctx.Pipe()
            p = ctx.Process(target=_worker, args=(b, seed * 100 + w, envs_per_worker, effector, task_space or {}),
                            daemon=True)
            p.start()
            self.pipes.append(a)
            self.procs.append(p)
        self.k = envs_per_worker
        self.n = workers * envs_per_worker

    def reset(self) -> np.ndarray:
        for p in self.pipes:
            p.send(("reset", None))
        return np.concatenate([p.recv() for p in self.pipes])

    def step(self, actions: np.ndarray):
        for i, p in enumerate(self.pipes):
            p.send(("step", actions[i * self.k:(i + 1) * self.k]))
        return [x for p in self.pipes for x in p.recv()]

    def evaluate(self, weights, mean, var, seed: int, n: int) -> list:
        parts = len(self.pipes)
        for i, p in enumerate(self.pipes):
            p.send(("eval", (weights, mean, var, seed, n, i, parts)))
        return [r for p in self.pipes for r in p.recv()]

    def close(self) -> None:
        for p in self.pipes:
            try:
                p.send(("close", None))
            except (BrokenPipeError, OSError):
                pass
        for p in self.procs:
            p.join(timeout=10)
            if p.is_alive():
                p.terminate()


# ----------------------------------------------------------------------------------- training
@dataclass(frozen=True)
class TrainConfig:
    minutes: float = 60.0
    seed: int = 0
    workers: int = 2
    eval_every: float = 2.5          # minutes of training between evaluations
    n_validation: int = 100
    n_heldout: int = 200
    effector: str = "fingertip"      # one of env.EFFECTORS
    max_dist: float = 0.30           # m, training starts at most this far from the goal
    open_x_max: float = OPEN_X_MAX   # m, the farthest goal not at the wall (training and held-out)
    reach: bool = False              # the fingertip kept within the arm's reach too (the hand always is)
    settle: bool = False             # success needs the object at rest in the goal (training and held-out)
    init: str | None = None          # checkpoint.pt to continue from, or a policy .npz (actor only)
    init_std: float = 0.09           # action std when starting from a policy .npz (it stores none)
    critic_warmup: int = 10          # PPO updates of the critic alone after a policy .npz start
    obstacles: bool = False          # tasks with an obstacle beside the path, which the policy sees
    sees_reach: bool = False         # the policy sees the arm's reach (env.REACH_OBS_NAMES)
    wall_x: tuple[float, float] | None = None   # m: the wall of goals off it moved within this range

    def task_space(self) -> dict:
        """`make_env`'s task arguments."""
        return {"max_dist": self.max_dist, "obstacles": self.obstacles, "open_x_max": self.open_x_max,
                "reach": self.reach, "settle": self.settle, "sees_reach": self.sees_reach, "wall_x": self.wall_x}

    def __post_init__(self):
        if self.effector not in EFFECTORS:
            raise ValueError(f"unknown effector {self.effector!r}; expected one of {', '.join(EFFECTORS)}")
        if (self.obstacles or self.sees_reach or self.wall_x is not None) and self.effector == "panda":
            raise ValueError("obstacles, the reach inputs and moved walls are trained on a floating effector, "
                             "not on the Panda")


def export(path: Path, model, obs_rms, meta: dict) -> None:
    arrays = model.actor_arrays()
    np.savez(path, obs_mean=obs_rms.mean, obs_var=obs_rms.var, **arrays)
    path.with_suffix(".json").write_text(json.dumps(meta, indent=2) + "\n")


def _into(dst, src, path) -> None:
    """Copy weights `src` into `dst`; inputs `dst` has beyond `src`'s get zero weight."""
    if src.shape[1] > dst.shape[1]:
        raise ValueError(f"{path}: the policy has {src.shape[1]} inputs, the effector's observation "
                         f"only {dst.shape[1]}")
    dst.zero_()
    dst[:, :src.shape[1]] = src


def _obs_stats_into(obs_rms, mean, var, count: float) -> int:
    """Observation statistics for the first len(mean) inputs (the rest are estimated from the first
    observations, `_new_input_stats`); returns len(mean)."""
    n = len(mean)
    obs_rms.mean[:n], obs_rms.var[:n] = mean, var
    obs_rms.count = count
    return n


def _new_input_stats(obs_rms, n_old: int, seen: np.ndarray) -> None:
    """Statistics of the inputs a started-from policy lacks, from observations `seen` (their weights
    start at zero, so this changes no action; it scales what they learn)."""
    new = seen[:, n_old:]
    obs_rms.mean[n_old:], obs_rms.var[n_old:] = new.mean(0), np.maximum(new.var(0), 1e-2)


def _check_inputs(path, names_from: tuple[str, ...], names: tuple[str, ...]) -> None:
    """A started-from policy's inputs must be the first ones of the new observation."""
    if tuple(names[:len(names_from)]) != tuple(names_from):
        extra = ", ".join(names_from[len(OBS_NAMES):]) or "the fingertip's only"
        raise ValueError(f"{path}: its inputs ({extra}) do not begin the new observation "
                         f"({', '.join(names[len(OBS_NAMES):])})")


def load_checkpoint(path, model, obs_rms, ret_rms, names: tuple[str, ...]) -> int:
    """Continue from a checkpoint.pt (weights only): actor, critic, log std and the running
    statistics; observation inputs beyond the checkpoint's get zero weight. Returns the number of
    inputs the checkpoint had."""
    import torch
    ck = torch.load(path, map_location="cpu", weights_only=True)
    _check_inputs(path, obs_names(ck.get("effector", "fingertip"), bool(ck.get("obstacles", False)),
                                  bool(ck.get("sees_reach", False))), names)
    state = model.state_dict()
    with torch.no_grad():
        for k, v in ck["model"].items():
            if state[k].shape == v.shape:
                state[k].copy_(v)
            else:                           # first layers: the new inputs' columns stay zero
                _into(state[k], v, path)
    ret_rms.var = ck["ret_var"].numpy()
    ret_rms.count = 1e6
    return _obs_stats_into(obs_rms, ck["obs_mean"].numpy(), ck["obs_var"].numpy(), float(ck.get("obs_count", 1e6)))


def load_policy(path, model, obs_rms, std: float, names: tuple[str, ...]) -> int:
    """Start from a shipped policy (.npz: the actor and its observation statistics, no critic):
    the actor's weights (inputs beyond the policy's at zero weight), the statistics, and `std`.
    Returns the number of inputs the policy had."""
    import torch

    from ..primitives.push_policy import PushNetwork
    pol = PushNetwork.load(path)
    _check_inputs(path, tuple(pol.meta.get("observation", {}).get("names", OBS_NAMES)), names)
    lin = [m for m in model.actor if isinstance(m, torch.nn.Linear)]
    with torch.no_grad():
        for m, W, b in zip(lin, pol.W, pol.b):
            _into(m.weight, torch.as_tensor(W.T, dtype=m.weight.dtype), path)
            m.bias.copy_(torch.as_tensor(b))
        model.log_std.fill_(float(np.log(std)))
    return _obs_stats_into(obs_rms, pol.mean, 1.0 / pol.inv_std ** 2 - 1e-8, 1e6)


def train(output: Path, cfg: TrainConfig = TrainConfig(), ppo_cfg=None, console=None) -> dict:
    import torch
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from . import ppo

    torch.set_num_threads(1)
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    ppo_cfg = ppo.PPOConfig() if ppo_cfg is None else ppo_cfg
    console = Console() if console is None else console
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    run_dir = output.parent / f"{output.stem}_train"
    run_dir.mkdir(exist_ok=True)

    names = obs_names(cfg.effector, cfg.obstacles, cfg.sees_reach)
    n_obs = len(names)
    model = ppo.ActorCritic(n_obs, ACT_DIM, ppo_cfg)
    opt = torch.optim.Adam(model.parameters(), lr=ppo_cfg.lr, eps=1e-5)
    obs_rms, ret_rms = ppo.RunningMeanStd((n_obs,)), ppo.RunningMeanStd()
    warmup, n_old = 0, n_obs
    if cfg.init is not None and str(cfg.init).endswith(".npz"):
        n_old = load_policy(cfg.init, model, obs_rms, cfg.init_std, names)
        warmup = cfg.critic_warmup      # a fresh critic first learns the policy's values
    elif cfg.init is not None:
        n_old = load_checkpoint(cfg.init, model, obs_rms, ret_rms, names)
    venv = VecEnv(cfg.workers, ppo_cfg.envs_per_worker, cfg.seed, cfg.effector, cfg.task_space())
    N, T = venv.n, ppo_cfg.horizon
    meta = {
        "kind": "extretarget push policy", "format": "npz: W0,b0,W1,b1,W2,b2 (x @ W + b, tanh hidden), "
        "obs_mean, obs_var (x = clip((obs - mean) / sqrt(var + 1e-8), -10, 10))",
        "observation": {"dim": n_obs, "names": list(names), "effector": cfg.effector,
                        "obstacles": cfg.obstacles, "sees_reach": cfg.sees_reach, "frames": "G: goal frame (planar), "
                        "O: object frame; poses from the tracker, velocities by differencing it"},
        "action": {"dim": ACT_DIM, "meaning": "planar fingertip (TCP) velocity in the goal frame",
                   "scale_m_s": MAX_SPEED, "range": [-1, 1], "control_hz": CONTROL_HZ},
        "success": {"pos_tol_m": POS_TOL, "rot_tol_rad": ROT_TOL, "episode_steps": EPISODE_STEPS},
        "training": {"config": cfg.__dict__, "ppo": ppo_cfg.dict(), "envs": N, "torch": torch.__version__,
                     "machine": f"{platform.machine()} {os.cpu_count()} cpus"},
    }
    progress_f = (run_dir / "progress.csv").open("w", newline="")
    curve_f = (run_dir / "curve.csv").open("w", newline="")
    plog = csv.writer(progress_f)
    plog.writerow(["minutes", "env_steps", "episodes", "train_success", "mean_reward", "pi_loss", "v_loss",
                   "kl", "std", "lr", "steps_per_s"])
    clog = csv.writer(curve_f)
    clog.writerow(["minutes", "env_steps", "heldout_success", "heldout_wall", "heldout_no_wall",
                   "validation_success", "eval_seconds"])
    curve, best = [], (-1.0, None)
    budget = 60.0 * cfg.minutes
    train_time, next_eval, steps, episodes = 0.0, 60.0 * cfg.eval_every, 0, 0
    obs = venv.reset()
    if n_old < n_obs:
        seen = [obs] + [np.stack([x[0] for x in venv.step(np.zeros((N, ACT_DIM)))]) for _ in range(16)]
        _new_input_stats(obs_rms, n_old, np.concatenate(seen))
    ret_acc = np.zeros(N)
    recent: list[bool] = []

    def evaluate() -> None:
        nonlocal best
        t = time.perf_counter()
        w = model.actor_arrays()
        val = summarise(venv.evaluate(w, obs_rms.mean, obs_rms.var, VALIDATION_SEED, cfg.n_validation))
        held = summarise(venv.evaluate(w, obs_rms.mean, obs_rms.var, HELDOUT_SEED, cfg.n_heldout))
        secs = time.perf_counter() - t
        point = {"minutes": round(train_time / 60.0, 2), "env_steps": steps, "heldout": held, "validation": val}
        curve.append(point)
        clog.writerow([point["minutes"], steps, held["success"], held["wall"], held["no_wall"], val["success"],
                       round(secs, 1)])
        curve_f.flush()
        console.print(f"[bold]{point['minutes']:6.1f} min[/] {steps:>9,} steps  held-out {held['success']:5.1f}% "
                      f"(wall {held['wall']}, no wall {held['no_wall']})  validation {val['success']:5.1f}%",
                      highlight=False)
        if val["success"] >= best[0]:
            best = (val["success"], point)
            export(output, model, obs_rms, meta | {"evaluation": {"heldout": held, "effector": cfg.effector,
                                                                  "validation": val,
                                                                  "minutes": point["minutes"], "env_steps": steps},
                                                   "curve": curve})
        torch.save({"model": model.state_dict(), "opt": opt.state_dict(),
                    "obs_mean": torch.as_tensor(obs_rms.mean), "obs_var": torch.as_tensor(obs_rms.var),
                    "ret_var": torch.as_tensor(ret_rms.var), "obs_count": obs_rms.count,
                    "minutes": train_time / 60.0, "steps": steps, "effector": cfg.effector,
                    "obstacles": cfg.obstacles, "sees_reach": cfg.sees_reach},
                   run_dir / "checkpoint.pt")

    buf = {k: np.zeros((T, N) + s, dtype=np.float32) for k, s in
           (("obs", (n_obs,)), ("act", (ACT_DIM,)), ("logp", ()), ("val", ()), ("rew", ()), ("done", ()))}
    columns = [TextColumn("[progress.description]{task.description}"), BarColumn(), TimeRemainingColumn()]
    try:
        with Progress(*columns, console=console, transient=False) as bar:
            job = bar.add_task("training", total=budget)
            while train_time < budget:
                t0 = time.perf_counter()
                frac = min(train_time / budget, 1.0)
                lr = ppo_cfg.lr + frac * (ppo_cfg.lr_final - ppo_cfg.lr)
                for g in opt.param_groups:
                    g["lr"] = lr
                obs_rms.update(obs)
                for t in range(T):
                    o = obs_rms.normalise(obs)
                    a, logp, v = model.act(o)
                    out = venv.step(a)
                    nxt = np.stack([x[0] for x in out])
                    rew = np.array([x[1] for x in out])
                    term = np.array([x[2] for x in out])
                    trunc = np.array([x[3] for x in out])
                    ret_acc = ret_acc * ppo_cfg.gamma + rew
                    ret_rms.update(ret_acc)
                    ret_acc[term | trunc] = 0.0
                    r = rew / np.sqrt(ret_rms.var + 1e-8)
                    finals = [i for i, x in enumerate(out) if x[4] is not None]
                    if finals:
                        with torch.no_grad():
                            fo = obs_rms.normalise(np.stack([out[i][4] for i in finals]))
                            r[finals] += ppo_cfg.gamma * model.value(torch.as_tensor(fo)).numpy()
                    for x in out:
                        if x[5] is not None:
                            recent.append(bool(x[5]))
                            episodes += 1
                    buf["obs"][t], buf["act"][t], buf["logp"][t], buf["val"][t] = o, a, logp, v
                    buf["rew"][t], buf["done"][t] = r, term | trunc
                    obs = nxt
                    if t % 16 == 15:
                        obs_rms.update(obs)
                with torch.no_grad():
                    last_v = model.value(torch.as_tensor(obs_rms.normalise(obs))).numpy()
                adv, ret = ppo.gae(buf["rew"], buf["val"], buf["done"], last_v, ppo_cfg.gamma, ppo_cfg.lam)
                batch = {"obs": buf["obs"].reshape(T * N, -1), "act": buf["act"].reshape(T * N, -1),
                         "logp": buf["logp"].reshape(-1), "adv": adv.reshape(-1).astype(np.float32),
                         "ret": ret.reshape(-1).astype(np.float32)}
                stats = ppo.update(model, opt, batch, ppo_cfg, rng, actor=warmup <= 0)
                warmup -= 1
                steps += T * N
                dt = time.perf_counter() - t0
                train_time += dt
                recent = recent[-200:]
                sr = 100.0 * np.mean(recent) if recent else 0.0
                plog.writerow([round(train_time / 60.0, 3), steps, episodes, round(sr, 1),
                               round(float(buf["rew"].mean()), 4), round(stats["pi_loss"], 4),
                               round(stats["v_loss"], 4), round(stats["kl"], 5),
                               round(float(model.log_std.detach().exp().mean()), 4), f"{lr:.2e}", round(T * N / dt)])
                progress_f.flush()
                last = curve[-1]["heldout"]["success"] if curve else float("nan")
                bar.update(job, completed=min(train_time, budget),
                           description=f"training {steps:,} steps, {T * N / dt:,.0f}/s, train success "
                                       f"{sr:4.1f}%, held-out {last:.1f}%")
                if train_time >= next_eval or train_time >= budget:
                    evaluate()
                    next_eval += 60.0 * cfg.eval_every
    finally:
        venv.close()
        progress_f.close()
        curve_f.close()
    # The shipped metadata's curve covers the whole run, whichever checkpoint was picked.
    meta_path = output.with_suffix(".json")
    shipped = json.loads(meta_path.read_text())
    shipped["curve"] = curve
    shipped["training"]["minutes_trained"] = round(train_time / 60.0, 2)
    shipped["training"]["env_steps"] = steps
    meta_path.write_text(json.dumps(shipped, indent=2) + "\n")
    plot_curve(curve, output.parent / f"{output.stem}_curve.png", "Learned push, " + ("the simulated arm" if cfg.effector == "panda" else f"floating {cfg.effector}")
               + (f" (from {Path(cfg.init).parent.parent.name})" if cfg.init else ""))
    return shipped


def plot_curve(curve: list[dict], path: Path, title: str = "Learned push, floating fingertip") -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5), dpi=120)
    m = [c["minutes"] for c in curve]
    ax.plot(m, [c["heldout"]["success"] for c in curve], "o-", label="held-out (200 tasks)")
    ax.plot(m, [c["heldout"]["wall"] for c in curve], ":", label="held-out, goal at the wall")
    ax.plot(m, [c["validation"]["success"] for c in curve], "--", alpha=0.6, label="validation (100, selection)")
    ax.axhline(90, color="grey", lw=0.8)
    ax.set_xlabel("minutes of training (2 cores)")
    ax.set_ylabel("success %  (2 cm, 0.25 rad)")
    ax.set_ylim(0, 100)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def ppo_config(lr: float | None):
    """PPO settings, with the initial learning rate overridden (fine-tuning starts lower)."""
    from . import ppo
    return ppo.PPOConfig() if lr is None else ppo.PPOConfig(lr=lr)
