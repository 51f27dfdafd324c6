"""HER relabelling at sampling time: transitions of stored episodes get goals they achieved later.

Time-limit ends are never terminal, so every transition bootstraps, except, when asked for (DRLib's variant), a
relabelled one whose goal is the very next achieved goal, which a batch then marks ``terminal``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from zarm_envs.trainer.episode_buffer import EpisodeBuffer
from zarm_envs.trainer.errors import ReplayError

RewardFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass
class Batch:
    """One sampled, relabelled mini-batch (raw, un-normalised values)."""

    obs: np.ndarray
    next_obs: np.ndarray
    goal: np.ndarray
    action: np.ndarray
    reward: np.ndarray
    indices: np.ndarray
    """Flat transition indices the batch came from (for priority write-back)."""
    relabelled: np.ndarray
    """True where the goal was replaced by an achieved goal."""
    future_t: np.ndarray
    """Index into the episode's achieved goals that supplied the goal (-1 where not relabelled)."""
    terminal: np.ndarray | None = None
    """1.0 where the target must not bootstrap (see `HindsightRelabeller`'s next_goal_terminal), else 0.0;
    None when no row is ever terminal."""
    discount: np.ndarray | None = None
    """Per-row discount of the bootstrap value, gamma^m for an m-step return (`HindsightRelabeller`'s n_step);
    None for one-step batches, whose discount is gamma."""
    weight: np.ndarray | None = None
    """Importance-sampling weight per row (set by ``HindsightReplay.sample``; None: not drawn by priority)."""


class HindsightRelabeller:
    """Builds relabelled batches from chosen transitions.

    Args:
        episodes: The stored episodes.
        reward_fn: Batched ``compute_reward(achieved_goal, desired_goal)`` of the env.
        strategy: ``future`` (goal = achieved goal at a step in t+1..T, the next one included), ``final``
            (step T) or ``episode`` (any step in 1..T).
        k: Relabel ratio; a sample is relabelled with probability ``1 - 1 / (1 + k)``.
        next_goal_terminal: Mark a sample terminal when its goal was relabelled to the achieved goal of the very
            next step (``future_t == t + 1``, reward 0), so its target is the reward alone, as DRLib's HER does.
            Off (the default, as baselines), every sample bootstraps.
        n_step: Rewards per target: a sample at step t gets the discounted sum of the m = min(n_step, T - t)
            rewards r_t..r_{t+m-1} for its goal, ``next_obs`` = s_{t+m} and ``discount`` = gamma^m (a terminal
            sample keeps m = 1). 1 (the default) gives one-step batches.
        gamma: Discount used to sum an n-step return (only read when n_step > 1).
    """

    def __init__(self, episodes: EpisodeBuffer, reward_fn: RewardFn, strategy: str = "future", k: float = 4.0,
                 next_goal_terminal: bool = False, n_step: int = 1, gamma: float = 0.98) -> None:
        if strategy not in ("future", "final", "episode"):
            raise ReplayError(f"unknown HER strategy {strategy!r}; choose one of future, final, episode")
        if k < 0:
            raise ReplayError(f"HER k must be >= 0, got {k}")
        if int(n_step) != n_step or n_step < 1:
            raise ReplayError(f"n_step must be an integer >= 1, got {n_step}")
        self.n_step = int(n_step)
        self.gamma = float(gamma)
        self.episodes = episodes
        self.reward_fn = reward_fn
        self.strategy = strategy
        self.relabel_prob = 1.0 - 1.0 / (1.0 + k)
        self.next_goal_terminal = bool(next_goal_terminal)

    def goal_steps(self, t: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """For transitions at steps ``t``, the step in [1, T] whose achieved goal becomes the new goal."""
        T = self.episodes.horizon
        if self.strategy == "future":
            # ag[t + 1] is the goal achieved by this very transition: including it gives every batch some
            # reward-0 samples, which is what lets the critic learn from the start.
            return rng.integers(t + 1, T + 1)
        if self.strategy == "final":
            return np.full_like(t, T)
        return rng.integers(1, T + 1, size=t.shape)

    def batch(self, indices: np.ndarray, rng: np.random.Generator) -> Batch:
        """Relabel and assemble the transitions ``indices`` (flat); rewards recomputed in one batched call."""
        indices = np.asarray(indices, dtype=np.int64)
        rp = self.episodes
        ep, t = np.divmod(indices, rp.horizon)
        goal = rp.g[ep, t].copy()
        relabel = rng.random(indices.shape) < self.relabel_prob
        future_t = np.where(relabel, self.goal_steps(t, rng), -1)
        goal[relabel] = rp.ag[ep[relabel], future_t[relabel]]
        terminal = (future_t == t + 1).astype(np.float32) if self.next_goal_terminal else None
        if self.n_step == 1:
            reward = np.asarray(self.reward_fn(rp.ag[ep, t + 1], goal), dtype=np.float32).reshape(-1)
            return Batch(obs=rp.obs[ep, t], next_obs=rp.obs[ep, t + 1], goal=goal, action=rp.actions[ep, t],
                         reward=reward, indices=indices, relabelled=relabel, future_t=future_t, terminal=terminal)
        reward, m = self._n_step_returns(ep, t, goal, terminal)
        return Batch(obs=rp.obs[ep, t], next_obs=rp.obs[ep, t + m], goal=goal, action=rp.actions[ep, t],
                     reward=reward, indices=indices, relabelled=relabel, future_t=future_t, terminal=terminal,
                     discount=(self.gamma ** m).astype(np.float32))

    def _n_step_returns(self, ep: np.ndarray, t: np.ndarray, goal: np.ndarray,
                        terminal: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """Discounted sums of the next m rewards for each row's goal (one batched reward call), and m."""
        T, n = self.episodes.horizon, self.n_step
        m = np.minimum(n, T - t)
        if terminal is not None:
            m = np.where(terminal > 0, 1, m)
        steps = np.arange(n)
        ag_t = np.minimum(t[:, None] + 1 + steps, T)  # (B, n) achieved-goal index after each of the n steps
        achieved = self.episodes.ag[ep[:, None], ag_t].reshape(-1, goal.shape[1])
        rewards = np.asarray(self.reward_fn(achieved, np.repeat(goal, n, axis=0)), dtype=np.float64).reshape(-1, n)
        weights = np.where(steps < m[:, None], self.gamma ** steps, 0.0)
        return (rewards * weights).sum(axis=1).astype(np.float32), m
