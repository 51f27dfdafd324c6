"""The replay: one object that stores episodes, samples relabelled prioritized batches and takes priorities.

Inside it, three parts share one flat transition index ``slot * T + t``: the episode ring buffer
(`EpisodeBuffer`), HER relabelling at sampling time (`HindsightRelabeller`) and the priorities
(`Prioritizer`: uniform for HER, rank-based or proportional for PHER). The training loop only sees episodes
going in, batches coming out and |TD errors| going back.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from zarm_envs.trainer.episode_buffer import EpisodeBuffer
from zarm_envs.trainer.errors import ReplayError
from zarm_envs.trainer.hindsight import Batch, HindsightRelabeller
from zarm_envs.trainer.prioritized import Prioritizer


class HindsightReplay:
    """Episodes in, relabelled prioritized batches out, priorities back.

    Args:
        episodes: The episode ring buffer.
        relabeller: HER relabelling over ``episodes``.
        prioritizer: Priorities over ``episodes``' flat transition indices (capacity ``episodes.capacity``).
    """

    def __init__(self, episodes: EpisodeBuffer, relabeller: HindsightRelabeller, prioritizer: Prioritizer) -> None:
        if relabeller.episodes is not episodes or prioritizer.capacity != episodes.capacity:
            raise ReplayError("the relabeller and the prioritizer must work on the replay's own episode buffer")
        self.episodes = episodes
        self.relabeller = relabeller
        self.prioritizer = prioritizer

    def add_episode(self, obs: np.ndarray, ag: np.ndarray, g: np.ndarray, actions: np.ndarray,
                    rng: np.random.Generator) -> Batch:
        """Store one episode (overwriting the oldest when full) with the maximum priority.

        Args:
            obs: (T + 1, obs_dim) observations.
            ag: (T + 1, goal_dim) achieved goals.
            g: (T, goal_dim) desired goals.
            actions: (T, action_dim) actions.
            rng: Source of the relabelling draws.

        Returns:
            The episode's T transitions, relabelled as a training batch would be: the normaliser's statistics
            are taken over these, so they include relabelled goals.
        """
        new = self.episodes.store_episode(obs, ag, g, actions)
        self.prioritizer.add(new)
        return self.relabeller.batch(new, rng)

    def sample(self, batch_size: int, rng: np.random.Generator) -> Batch:
        """Draw ``batch_size`` transitions by priority, relabel them, attach their importance-sampling weights."""
        indices, weights = self.prioritizer.sample(batch_size, rng)
        batch = self.relabeller.batch(indices, rng)
        batch.weight = weights
        return batch

    def update_priorities(self, indices: np.ndarray, td_abs: np.ndarray) -> None:
        """Write back the |TD error| of the transitions ``indices`` trained on (no-op for uniform HER)."""
        self.prioritizer.update(indices, td_abs)

    @property
    def beta(self) -> float:
        """Exponent of the importance-sampling weights (annealed by the loop)."""
        return self.prioritizer.beta

    @beta.setter
    def beta(self, value: float) -> None:
        self.prioritizer.beta = float(value)

    @property
    def n_transitions(self) -> int:
        """Stored transitions."""
        return self.episodes.n_transitions

    def state_dict(self) -> dict[str, Any]:
        """The stored episodes, the priorities and beta."""
        return {"episodes": self.episodes.state_dict(), "priorities": self.prioritizer.state_dict(),
                "beta": self.prioritizer.beta}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore from ``state_dict()``."""
        self.episodes.load_state_dict(state["episodes"])
        self.prioritizer.load_state_dict(state["priorities"])
        self.prioritizer.beta = float(state["beta"])
