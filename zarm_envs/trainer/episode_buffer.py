"""Ring buffer of fixed-length episodes of goal-env dict observations.

Storage is by whole episodes of length T: ``obs`` and ``ag`` hold T + 1 entries (the last one is the
observation after the final step), ``g`` and ``actions`` hold T. Transition (slot e, step t) has the flat
index ``e * T + t``; relabelling and priorities work on these indices. No ``done`` is stored: time-limit ends
are not terminal.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from zarm_envs.trainer.errors import ReplayError


class EpisodeBuffer:
    """Ring buffer of fixed-length episodes.

    Args:
        capacity: Capacity in transitions; rounded down to whole episodes (at least one).
        horizon: Episode length T.
        obs_dim: Size of ``observation``.
        goal_dim: Size of ``achieved_goal`` / ``desired_goal``.
        action_dim: Size of the action.
    """

    def __init__(self, capacity: int, horizon: int, obs_dim: int, goal_dim: int, action_dim: int) -> None:
        if horizon < 1:
            raise ReplayError(f"episode length must be >= 1, got {horizon}")
        self.horizon = int(horizon)
        self.n_slots = max(1, int(capacity) // self.horizon)
        self.capacity = self.n_slots * self.horizon
        T, E = self.horizon, self.n_slots
        self.obs = np.zeros((E, T + 1, obs_dim), dtype=np.float32)
        self.ag = np.zeros((E, T + 1, goal_dim), dtype=np.float32)
        self.g = np.zeros((E, T, goal_dim), dtype=np.float32)
        self.actions = np.zeros((E, T, action_dim), dtype=np.float32)
        self.next_slot = 0
        self.n_episodes = 0
        """Filled slots (<= n_slots)."""
        self.episodes_added = 0

    def store_episode(self, obs: np.ndarray, ag: np.ndarray, g: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """Write one episode into the next slot (overwriting the oldest when full).

        Args:
            obs: (T + 1, obs_dim) observations.
            ag: (T + 1, goal_dim) achieved goals.
            g: (T, goal_dim) desired goals.
            actions: (T, action_dim) actions.

        Returns:
            The T flat transition indices written.
        """
        T = self.horizon
        expected = {"obs": (T + 1, self.obs.shape[2]), "ag": (T + 1, self.ag.shape[2]),
                    "g": (T, self.g.shape[2]), "actions": (T, self.actions.shape[2])}
        for name, value in (("obs", obs), ("ag", ag), ("g", g), ("actions", actions)):
            if np.shape(value) != expected[name]:
                raise ReplayError(f"episode {name} has shape {np.shape(value)}, expected {expected[name]}")
        slot = self.next_slot
        self.obs[slot], self.ag[slot], self.g[slot], self.actions[slot] = obs, ag, g, actions
        self.next_slot = (slot + 1) % self.n_slots
        self.n_episodes = min(self.n_episodes + 1, self.n_slots)
        self.episodes_added += 1
        return slot * T + np.arange(T, dtype=np.int64)

    @property
    def n_transitions(self) -> int:
        """Filled transitions."""
        return self.n_episodes * self.horizon

    def state_dict(self) -> dict[str, Any]:
        """The filled part of the buffer and the ring position."""
        n = self.n_episodes
        return {"obs": self.obs[:n].copy(), "ag": self.ag[:n].copy(), "g": self.g[:n].copy(),
                "actions": self.actions[:n].copy(), "next_slot": self.next_slot, "n_episodes": n,
                "episodes_added": self.episodes_added}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore from ``state_dict()`` (the capacity must be at least the stored episodes)."""
        n = int(state["n_episodes"])
        if n > self.n_slots:
            raise ReplayError(f"checkpoint holds {n} episodes but this buffer has {self.n_slots} slots")
        self.obs[:n], self.ag[:n], self.g[:n], self.actions[:n] = (
            state["obs"], state["ag"], state["g"], state["actions"])
        self.next_slot = int(state["next_slot"])
        self.n_episodes = n
        self.episodes_added = int(state["episodes_added"])
