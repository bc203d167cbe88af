"""A shipped push policy in numpy: the actor MLP (tanh hidden layers) and its observation
normalisation, loaded from an npz without pickle. Deterministic: the Gaussian's mean, clipped."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

OBS_CLIP = 10.0


class PolicyError(ValueError):
    """A policy file that cannot be used."""


class PushNetwork:
    def __init__(self, weights: dict[str, np.ndarray], obs_mean: np.ndarray, obs_var: np.ndarray,
                 meta: dict | None = None):
        n = sum(1 for k in weights if k.startswith("W"))
        self.W = [np.asarray(weights[f"W{i}"], dtype=np.float64) for i in range(n)]
        self.b = [np.asarray(weights[f"b{i}"], dtype=np.float64) for i in range(n)]
        self.mean = np.asarray(obs_mean, dtype=np.float64)
        self.inv_std = 1.0 / np.sqrt(np.asarray(obs_var, dtype=np.float64) + 1e-8)
        self.meta = meta or {}
        if self.W[0].shape[0] != self.mean.shape[0]:
            raise PolicyError(f"policy input size {self.W[0].shape[0]} != observation size {self.mean.shape[0]}")

    @property
    def obs_dim(self) -> int:
        return self.W[0].shape[0]

    @classmethod
    def load(cls, path: str | Path) -> "PushNetwork":
        path = Path(path)
        if not path.is_file():
            raise PolicyError(f"push policy not found: {path}")
        try:
            with np.load(path, allow_pickle=False) as z:
                arrays = {k: z[k] for k in z.files}
        except (OSError, ValueError) as e:
            raise PolicyError(f"{path}: not a policy npz ({e})") from None
        meta_path = path.with_suffix(".json")
        meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
        try:
            weights = {k: v for k, v in arrays.items() if k[0] in "Wb" and k[1:].isdigit()}
            return cls(weights, arrays["obs_mean"], arrays["obs_var"], meta)
        except KeyError as e:
            raise PolicyError(f"{path}: missing array {e}") from None

    def save(self, path: str | Path) -> None:
        arrays = {f"W{i}": W.astype(np.float32) for i, W in enumerate(self.W)}
        arrays |= {f"b{i}": b.astype(np.float32) for i, b in enumerate(self.b)}
        np.savez(path, obs_mean=self.mean, obs_var=1.0 / self.inv_std ** 2 - 1e-8, **arrays)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Action(s) in [-1, 1] for one observation [obs_dim] or a batch [n, obs_dim]."""
        x = np.clip((np.asarray(obs, dtype=np.float64) - self.mean) * self.inv_std, -OBS_CLIP, OBS_CLIP)
        for W, b in zip(self.W[:-1], self.b[:-1]):
            x = np.tanh(x @ W + b)
        return np.clip(x @ self.W[-1] + self.b[-1], -1.0, 1.0)
