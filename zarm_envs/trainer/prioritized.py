"""Which stored transitions a mini-batch trains on: uniform, proportional or rank-based priorities.

Priority design (design A of the reference): one priority per *stored* transition (episode slot, t). Goals
are relabelled at sampling time; the |TD error| of the relabelled sample that was trained on is written back
to the stored transition it came from. So a priority is a running, noisy estimate of how surprising that
transition is over the goals HER draws for it. Chosen over B (one priority per (transition, goal) pair,
(1 + k) x memory and goals frozen at storage) and C (two-level episode/pair trees) because it keeps HER's
fresh relabelling at every sample, costs one float per transition, and makes uniform HER exactly the same
code path with priorities switched off. The cost: a priority measured under one relabelled goal is reused
for the next, different goal.

Importance-sampling weights: w_i = (N P(i))^-beta / max_j (N P(j))^-beta, normalised by the maximum over
*all filled transitions* (not over the batch), so w lies in (0, 1] and does not depend on what else was
drawn. Proportional: max_j comes from the min-tree (smallest priority), so w_i = (p_i / p_min)^-beta.
Rank-based: the smallest probability is that of the last rank N, so w_i = (rank_i / N)^(alpha * beta).
Empty slots hold no priority and never enter either minimum. beta is annealed by training progress
(planned env steps), not by sample calls.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from zarm_envs.trainer.errors import ReplayError
from zarm_envs.trainer.sum_tree import MinTree, SumTree, last_occurrence


class Prioritizer(ABC):
    """Chooses flat transition indices in [0, capacity) and their importance-sampling weights."""

    def __init__(self, capacity: int) -> None:
        self.capacity = int(capacity)
        self.beta = 1.0

    @abstractmethod
    def add(self, indices: np.ndarray) -> None:
        """Register freshly written transitions (overwriting whatever those slots held)."""

    @abstractmethod
    def sample(self, batch_size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """Draw ``batch_size`` filled transition indices; returns (indices int64, IS weights float32)."""

    def update(self, indices: np.ndarray, td_abs: np.ndarray) -> None:
        """Write back |TD error| of the samples trained on (no-op for uniform sampling)."""

    @abstractmethod
    def state_dict(self) -> dict[str, Any]:
        """Arrays and scalars needed to restore this prioritizer."""

    @abstractmethod
    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore from ``state_dict()``."""


class UniformPrioritizer(Prioritizer):
    """Plain HER: every filled transition equally likely, all weights 1."""

    def __init__(self, capacity: int) -> None:
        super().__init__(capacity)
        self.filled = np.zeros(capacity, dtype=bool)
        self._valid: np.ndarray | None = None

    def add(self, indices: np.ndarray) -> None:
        self.filled[np.asarray(indices, dtype=np.int64)] = True
        self._valid = None

    def sample(self, batch_size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        if self._valid is None:
            self._valid = np.flatnonzero(self.filled)
        if self._valid.size == 0:
            raise ReplayError("cannot sample from an empty replay buffer")
        idx = self._valid[rng.integers(0, self._valid.size, size=batch_size)]
        return idx, np.ones(batch_size, dtype=np.float32)

    def state_dict(self) -> dict[str, Any]:
        return {"filled": np.flatnonzero(self.filled)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.filled[:] = False
        self.filled[state["filled"]] = True
        self._valid = None


class ProportionalPrioritizer(Prioritizer):
    """P(i) = p_i^alpha / sum_k p_k^alpha with p = |delta| + eps, via a sum-tree and a min-tree."""

    def __init__(self, capacity: int, alpha: float = 0.6, eps: float = 1e-6) -> None:
        super().__init__(capacity)
        self.alpha = float(alpha)
        self.eps = _checked_eps(eps)
        self.sum_tree = SumTree(capacity)
        self.min_tree = MinTree(capacity)
        self.max_priority = 1.0
        self.n_filled = 0

    def add(self, indices: np.ndarray) -> None:
        indices = np.asarray(indices, dtype=np.int64)
        value = self.max_priority**self.alpha
        self.n_filled += int(np.count_nonzero(self.sum_tree[indices] == 0))
        self.sum_tree.update(indices, value)
        self.min_tree.update(indices, value)

    def sample(self, batch_size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        idx = self.sum_tree.sample_stratified(batch_size, rng)
        p = self.sum_tree.levels[-1][idx]  # indices from the tree itself: no range check needed
        weights = np.power(p / self.min_tree.min, -self.beta, dtype=np.float32)
        return idx, weights

    def update(self, indices: np.ndarray, td_abs: np.ndarray) -> None:
        priority, largest = _priorities(td_abs, self.eps)
        self.max_priority = max(self.max_priority, largest)
        indices = np.asarray(indices, dtype=np.int64).reshape(-1)
        leaves, values = last_occurrence(indices, priority**self.alpha)  # sorted, unique
        if leaves.size and (leaves[0] < 0 or leaves[-1] >= self.capacity):
            self.sum_tree.check_indices(leaves)  # raises with the offending index
        self.sum_tree.write_unique(leaves, values)  # both trees share the checked, deduplicated batch
        self.min_tree.write_unique(leaves, values)

    def probabilities(self, indices: np.ndarray) -> np.ndarray:
        """P(i) of the given leaves."""
        return self.sum_tree[indices] / self.sum_tree.total

    def state_dict(self) -> dict[str, Any]:
        filled = np.flatnonzero(self.sum_tree.values() > 0)
        return {"indices": filled, "values": self.sum_tree.values()[filled].copy(),
                "max_priority": self.max_priority}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.sum_tree = SumTree(self.capacity)
        self.min_tree = MinTree(self.capacity)
        self.sum_tree.update(state["indices"], state["values"])
        self.min_tree.update(state["indices"], state["values"])
        self.max_priority = float(state["max_priority"])
        self.n_filled = len(state["indices"])


class RankPrioritizer(Prioritizer):
    """P(rank r) = r^-alpha / sum_{k<=N} k^-alpha, ranks by |delta| descending, kept current by re-sorting.

    The ranks are refreshed at the first sample after new transitions arrived, and after every ``sort_every``
    priority updates. A refresh re-sorts only what moved: the transitions written since the last one are taken
    out of the rank order (the rest is still sorted, its priorities unchanged), sorted among themselves, and
    merged back by binary search; ties put the moved transitions first (so new transitions, which enter with
    the maximum priority, lead their tie). When more than 1/8 of the transitions moved, or on the first
    refresh, it sorts everything. Sampling is stratified over the power law: the probability mass is cut into
    ``batch_size`` equal strata and one rank is drawn from each by inverse CDF, so the ranks follow the power
    law exactly (marginally).
    """

    def __init__(self, capacity: int, alpha: float = 0.6, eps: float = 1e-6, sort_every: int = 40) -> None:
        super().__init__(capacity)
        self.alpha = float(alpha)
        self.eps = _checked_eps(eps)
        self.sort_every = int(sort_every)
        self.priority = np.zeros(capacity, dtype=np.float64)  # 0 = empty slot
        self.max_priority = 1.0
        self._cdf = np.cumsum(np.arange(1, capacity + 1, dtype=np.float64) ** -self.alpha)
        self._order = np.zeros(0, dtype=np.int64)
        self._order_key = np.zeros(0, dtype=np.float64)  # -priority of _order at the last sort (ascending)
        self._pending = np.zeros(0, dtype=np.int64)
        self._moved: list[np.ndarray] = []  # transitions re-prioritised since the last sort
        self._dirty = True
        self._updates_since_sort = 0

    def add(self, indices: np.ndarray) -> None:
        indices = np.asarray(indices, dtype=np.int64)
        fresh = indices[self.priority[indices] == 0]  # slots filled for the first time
        if fresh.size:
            self._pending = np.concatenate([self._pending, fresh])
        self.priority[indices] = self.max_priority
        self._moved.append(indices)
        self._dirty = True

    def _sort(self) -> None:
        fresh, moved = self._pending, np.unique(np.concatenate([self._pending, *self._moved]))
        if self._order.size == 0 or 8 * moved.size > self._order.size + fresh.size:
            # Everything, from the previous order (new slots first): a stable sort (timsort) of a nearly
            # sorted array is several times faster than from scratch, and ties keep their previous order.
            candidates = np.concatenate([fresh, self._order])
            self._order = candidates[np.argsort(-self.priority[candidates], kind="stable")]
            self._order_key = -self.priority[self._order]
        else:
            is_moved = np.zeros(self.capacity, dtype=bool)
            is_moved[moved] = True
            stay = ~is_moved[self._order]
            kept, kept_key = self._order[stay], self._order_key[stay]
            moved = moved[np.argsort(-self.priority[moved], kind="stable")]
            moved_key = -self.priority[moved]
            at = np.searchsorted(kept_key, moved_key, side="left")  # before kept ones of equal priority
            self._order = np.insert(kept, at, moved)
            self._order_key = np.insert(kept_key, at, moved_key)
        self._pending = np.zeros(0, dtype=np.int64)
        self._moved = []
        self._dirty = False
        self._updates_since_sort = 0

    @property
    def n(self) -> int:
        """Number of ranked transitions (filled slots at the last sort)."""
        return int(self._order.size)

    def sample_ranks(self, batch_size: int, rng: np.random.Generator) -> np.ndarray:
        """Stratified draw of 0-based ranks in [0, N) following the power law."""
        if self._dirty or self._updates_since_sort >= self.sort_every:
            self._sort()
        n = self.n
        if n == 0:
            raise ReplayError("cannot sample from an empty replay buffer")
        mass = rng.random(batch_size)
        mass += np.arange(batch_size)
        mass *= self._cdf[n - 1] / batch_size
        return np.minimum(np.searchsorted(self._cdf[:n], mass, side="right"), n - 1)

    def sample(self, batch_size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        ranks = self.sample_ranks(batch_size, rng)
        weights = np.power((ranks + 1) / self.n, self.alpha * self.beta, dtype=np.float32)
        return self._order[ranks], weights

    def update(self, indices: np.ndarray, td_abs: np.ndarray) -> None:
        priority, largest = _priorities(td_abs, self.eps)
        self.max_priority = max(self.max_priority, largest)
        indices = np.asarray(indices, dtype=np.int64)
        self.priority[indices] = priority
        self._moved.append(indices)
        self._updates_since_sort += 1

    def state_dict(self) -> dict[str, Any]:
        filled = np.flatnonzero(self.priority > 0)
        moved = np.concatenate([np.zeros(0, dtype=np.int64), *self._moved])
        return {"indices": filled, "values": self.priority[filled].copy(), "max_priority": self.max_priority,
                "order": self._order.copy(), "order_key": self._order_key.copy(), "pending": self._pending.copy(),
                "moved": moved, "dirty": self._dirty, "updates_since_sort": self._updates_since_sort}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.priority[:] = 0
        self.priority[state["indices"]] = state["values"]
        self.max_priority = float(state["max_priority"])
        self._order = np.asarray(state["order"], dtype=np.int64)
        self._pending = np.asarray(state.get("pending", np.zeros(0)), dtype=np.int64)
        if "order_key" in state:
            self._order_key = np.asarray(state["order_key"], dtype=np.float64)
            self._moved = [np.asarray(state["moved"], dtype=np.int64)]
        else:  # a checkpoint from before the merge: the next sort re-sorts everything
            self._order_key = -self.priority[self._order]
            self._moved = [self._order.copy()]
        self._dirty = bool(state["dirty"])
        self._updates_since_sort = int(state["updates_since_sort"])


def _priorities(td_abs: np.ndarray, eps: float) -> tuple[np.ndarray, float]:
    """|delta| + eps and its maximum, refusing NaN or inf (which would corrupt the trees)."""
    priority = np.abs(np.asarray(td_abs, dtype=np.float64))
    priority += eps
    largest = float(priority.max())  # NaN if any is NaN, inf if any is inf
    if not np.isfinite(largest):
        raise ReplayError(f"TD errors must be finite, got {priority[~np.isfinite(priority)][0]!r}")
    return priority, largest


def make_prioritizer(replay: str, capacity: int, alpha: float, eps: float, sort_every: int) -> Prioritizer:
    """The prioritizer for a replay name: her -> uniform, pher-prop -> proportional, pher-rank -> rank."""
    if replay == "her":
        return UniformPrioritizer(capacity)
    if replay == "pher-prop":
        return ProportionalPrioritizer(capacity, alpha=alpha, eps=eps)
    if replay == "pher-rank":
        return RankPrioritizer(capacity, alpha=alpha, eps=eps, sort_every=sort_every)
    raise ReplayError(f"unknown replay {replay!r}; choose one of her, pher-rank, pher-prop")


def _checked_eps(eps: float) -> float:
    """The priority offset; a negative one would make priorities (and the sum-tree's total) NaN."""
    if not float(eps) >= 0:
        raise ReplayError(f"priority eps must be >= 0, got {eps}")
    return float(eps)
