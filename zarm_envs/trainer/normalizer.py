"""Running mean / standard deviation normalisers (as OpenAI baselines' HER: eps 0.01, clip +-5), and the
networks' input built from an observation and a goal."""

from __future__ import annotations

from typing import Any

import numpy as np


class Normalizer:
    """Normalises vectors with running statistics: clip((x - mean) / max(std, eps), -clip, clip).

    Args:
        size: Length of the vectors.
        eps: Floor of the standard deviation.
        clip: Bound of the normalised values.
    """

    def __init__(self, size: int, eps: float = 0.01, clip: float = 5.0) -> None:
        self.size = int(size)
        self.eps = float(eps)
        self.clip = float(clip)
        self.sum = np.zeros(size, dtype=np.float64)
        self.sumsq = np.zeros(size, dtype=np.float64)
        self.count = 0
        self.mean = np.zeros(size, dtype=np.float64)
        self.std = np.ones(size, dtype=np.float64)

    def update(self, x: np.ndarray) -> None:
        """Add a batch of vectors (shape (..., size)) to the statistics and refresh mean and std."""
        x = np.asarray(x, dtype=np.float64).reshape(-1, self.size)
        self.sum += x.sum(axis=0)
        self.sumsq += np.square(x).sum(axis=0)
        self.count += x.shape[0]
        self.mean = self.sum / self.count
        var = np.maximum(self.sumsq / self.count - np.square(self.mean), 0.0)
        self.std = np.sqrt(np.maximum(self.eps**2, var))

    def normalize(self, x: np.ndarray) -> np.ndarray:
        """Normalised copy of ``x`` as float32."""
        return np.clip((x - self.mean) / self.std, -self.clip, self.clip).astype(np.float32)

    def state_dict(self) -> dict[str, Any]:
        """Statistics to restore the normaliser."""
        return {"sum": self.sum.copy(), "sumsq": self.sumsq.copy(), "count": self.count,
                "mean": self.mean.copy(), "std": self.std.copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore from ``state_dict()``."""
        self.sum = np.array(state["sum"], dtype=np.float64)
        self.sumsq = np.array(state["sumsq"], dtype=np.float64)
        self.count = int(state["count"])
        self.mean = np.array(state["mean"], dtype=np.float64)
        self.std = np.array(state["std"], dtype=np.float64)


class InputNormalizer:
    """Turns raw (observation, goal) into the networks' input: clip, normalise each, concatenate.

    Args:
        obs_dim: Size of ``observation``.
        goal_dim: Size of the goal.
        clip_obs: Raw values are clipped to +-clip_obs before normalisation.
        eps: Floor of the standard deviations.
        clip: Bound of the normalised values.
    """

    def __init__(self, obs_dim: int, goal_dim: int, clip_obs: float = 200.0, eps: float = 0.01,
                 clip: float = 5.0) -> None:
        self.clip_obs = float(clip_obs)
        self.obs_norm = Normalizer(obs_dim, eps, clip)
        self.goal_norm = Normalizer(goal_dim, eps, clip)

    def __call__(self, obs: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """``[norm(clip(obs)), norm(clip(goal))]`` as float32, for a batch (shape (N, dim)) or one vector."""
        obs = np.clip(obs, -self.clip_obs, self.clip_obs)
        goal = np.clip(goal, -self.clip_obs, self.clip_obs)
        return np.concatenate([self.obs_norm.normalize(obs), self.goal_norm.normalize(goal)], axis=-1)

    def update(self, obs: np.ndarray, goal: np.ndarray) -> None:
        """Add raw observations and (relabelled) goals to the running statistics."""
        self.obs_norm.update(np.clip(obs, -self.clip_obs, self.clip_obs))
        self.goal_norm.update(np.clip(goal, -self.clip_obs, self.clip_obs))

    def state_dict(self) -> dict[str, Any]:
        """Both normalisers' statistics."""
        return {"obs": self.obs_norm.state_dict(), "goal": self.goal_norm.state_dict()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore from ``state_dict()``."""
        self.obs_norm.load_state_dict(state["obs"])
        self.goal_norm.load_state_dict(state["goal"])
