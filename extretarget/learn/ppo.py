"""Compact PPO (clipped surrogate, GAE) in torch for the push policy; training only.

Separate actor and critic MLPs (2 x 256, tanh), a state-independent Gaussian log std, observation
normalisation and reward scaling by running statistics (`RunningMeanStd`), truncated episodes
bootstrapped with the critic (done by the caller, which sees the final observation).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import torch
from torch import nn

OBS_CLIP = 10.0


@dataclass(frozen=True)
class PPOConfig:
    hidden: int = 256
    lr: float = 3e-4
    lr_final: float = 3e-5           # linear decay over the time budget
    gamma: float = 0.99
    lam: float = 0.95
    clip: float = 0.2
    epochs: int = 8
    minibatch: int = 1024
    vf_coef: float = 0.5
    ent_coef: float = 0.0
    max_grad_norm: float = 0.5
    target_kl: float = 0.03          # stop the epochs of an update early beyond this
    init_log_std: float = -0.5
    horizon: int = 256               # steps per env per update
    envs_per_worker: int = 8

    def dict(self) -> dict:
        return asdict(self)


class RunningMeanStd:
    """Mean and variance of a stream of batches (parallel algorithm of Chan et al.)."""

    def __init__(self, shape=()):
        self.mean = np.zeros(shape)
        self.var = np.ones(shape)
        self.count = 1e-4

    def update(self, x: np.ndarray) -> None:
        x = np.asarray(x, dtype=float).reshape(-1, *self.mean.shape)
        m, v, n = x.mean(0), x.var(0), x.shape[0]
        d = m - self.mean
        tot = self.count + n
        self.mean = self.mean + d * n / tot
        self.var = (self.var * self.count + v * n + d * d * self.count * n / tot) / tot
        self.count = tot

    def normalise(self, x: np.ndarray) -> np.ndarray:
        return np.clip((x - self.mean) / np.sqrt(self.var + 1e-8), -OBS_CLIP, OBS_CLIP).astype(np.float32)

    def state(self) -> dict:
        return {"mean": self.mean.copy(), "var": self.var.copy(), "count": np.array(self.count)}

    def load(self, state: dict) -> None:
        self.mean, self.var, self.count = (np.asarray(state["mean"], float), np.asarray(state["var"], float),
                                           float(state["count"]))


def mlp(n_in: int, hidden: int, n_out: int, out_gain: float) -> nn.Sequential:
    layers = [nn.Linear(n_in, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(), nn.Linear(hidden, n_out)]
    for layer in layers[::2]:
        nn.init.orthogonal_(layer.weight, gain=np.sqrt(2.0))
        nn.init.zeros_(layer.bias)
    nn.init.orthogonal_(layers[-1].weight, gain=out_gain)
    return nn.Sequential(*layers)


class ActorCritic(nn.Module):
    def __init__(self, obs_dim: int, act_dim: int, cfg: PPOConfig):
        super().__init__()
        self.actor = mlp(obs_dim, cfg.hidden, act_dim, 0.01)
        self.critic = mlp(obs_dim, cfg.hidden, 1, 1.0)
        self.log_std = nn.Parameter(torch.full((act_dim,), cfg.init_log_std))

    def dist(self, obs: torch.Tensor) -> torch.distributions.Normal:
        return torch.distributions.Normal(self.actor(obs), self.log_std.exp())

    def value(self, obs: torch.Tensor) -> torch.Tensor:
        return self.critic(obs).squeeze(-1)

    @torch.no_grad()
    def act(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        o = torch.as_tensor(obs)
        d = self.dist(o)
        a = d.sample()
        return a.numpy(), d.log_prob(a).sum(-1).numpy(), self.value(o).numpy()

    def actor_arrays(self) -> dict[str, np.ndarray]:
        """The actor's weights as float32 arrays W0, b0, W1, b1, W2, b2 (for `push_policy.PushNetwork`)."""
        lin = [m for m in self.actor if isinstance(m, nn.Linear)]
        out = {}
        for i, m in enumerate(lin):
            out[f"W{i}"] = m.weight.detach().numpy().T.astype(np.float32).copy()
            out[f"b{i}"] = m.bias.detach().numpy().astype(np.float32).copy()
        return out


def gae(rewards, values, dones, last_value, gamma: float, lam: float) -> tuple[np.ndarray, np.ndarray]:
    """Advantages and returns of a [T, N] rollout; `dones` ends the trace (the caller has already
    added gamma * V(final observation) to the reward of truncated steps)."""
    T = rewards.shape[0]
    adv = np.zeros_like(rewards)
    last = np.zeros(rewards.shape[1], dtype=rewards.dtype)
    for t in reversed(range(T)):
        v_next = last_value if t == T - 1 else values[t + 1]
        live = 1.0 - dones[t]
        delta = rewards[t] + gamma * v_next * live - values[t]
        last = delta + gamma * lam * live * last
        adv[t] = last
    return adv, adv + values


def update(model: ActorCritic, opt: torch.optim.Optimizer, batch: dict, cfg: PPOConfig,
           rng: np.random.Generator, actor: bool = True) -> dict:
    """PPO epochs over one rollout; returns mean losses and the last approximate KL. With
    actor=False only the critic learns (warming up a new critic under a given policy)."""
    obs = torch.as_tensor(batch["obs"])
    act = torch.as_tensor(batch["act"])
    old_logp = torch.as_tensor(batch["logp"])
    adv = torch.as_tensor(batch["adv"])
    ret = torch.as_tensor(batch["ret"])
    n = obs.shape[0]
    stats = {"pi_loss": 0.0, "v_loss": 0.0, "kl": 0.0, "updates": 0}
    for _ in range(cfg.epochs):
        perm = rng.permutation(n)
        for start in range(0, n, cfg.minibatch):
            idx = torch.as_tensor(perm[start:start + cfg.minibatch])
            d = model.dist(obs[idx])
            logp = d.log_prob(act[idx]).sum(-1)
            ratio = (logp - old_logp[idx]).exp()
            a = adv[idx]
            a = (a - a.mean()) / (a.std() + 1e-8)
            pi_loss = -torch.min(ratio * a, ratio.clamp(1 - cfg.clip, 1 + cfg.clip) * a).mean()
            v_loss = 0.5 * (model.value(obs[idx]) - ret[idx]).pow(2).mean()
            loss = cfg.vf_coef * v_loss
            if actor:
                loss = loss + pi_loss - cfg.ent_coef * d.entropy().sum(-1).mean()
            opt.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(model.parameters(), cfg.max_grad_norm)
            opt.step()
            with torch.no_grad():
                kl = float(((ratio - 1) - (logp - old_logp[idx])).mean())
            stats["pi_loss"] += float(pi_loss.detach())
            stats["v_loss"] += float(v_loss.detach())
            stats["kl"] = kl
            stats["updates"] += 1
        if stats["kl"] > cfg.target_kl:
            break
    k = max(stats["updates"], 1)
    stats["pi_loss"] /= k
    stats["v_loss"] /= k
    return stats
