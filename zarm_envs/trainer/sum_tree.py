"""Array-backed sum-tree and min-tree with batched, vectorised operations.

The trees are complete binary trees stored in one flat array: the root at index 1, node ``i`` has children
``2i`` and ``2i + 1``, and the ``capacity`` leaves (rounded up to a power of two) start at index ``size``.
Every operation works on a whole batch of leaves at once and walks the ``log2(size)`` levels with one numpy
expression per level, so sampling and updating a batch of 256 costs about 20 vectorised steps and no
per-sample Python loop.

Empty (never written) leaves hold 0 in the sum-tree and +inf in the min-tree, so they carry no sampling mass
and never enter the minimum used to normalise importance-sampling weights.
"""

from __future__ import annotations

import numpy as np

from zarm_envs.trainer.errors import ReplayError


def _tree_size(capacity: int) -> int:
    if capacity < 1:
        raise ReplayError(f"tree capacity must be >= 1, got {capacity}")
    return 1 << max(0, int(capacity - 1).bit_length())


def _last_occurrence(indices: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Deduplicate a batch keeping the last value written to each index (as a sequential loop would)."""
    reversed_idx = indices[::-1]
    unique, first_in_reversed = np.unique(reversed_idx, return_index=True)
    return unique, values[::-1][first_in_reversed]


class _SegmentTree:
    """Shared layout and batched update for the sum- and min-trees."""

    _neutral: float = 0.0

    def __init__(self, capacity: int) -> None:
        self.capacity = int(capacity)
        self.size = _tree_size(self.capacity)
        self.depth = self.size.bit_length() - 1
        self.nodes = np.full(2 * self.size, self._neutral, dtype=np.float64)

    def _combine(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _check(self, indices: np.ndarray) -> np.ndarray:
        indices = np.asarray(indices, dtype=np.int64).reshape(-1)
        if indices.size and (indices.min() < 0 or indices.max() >= self.capacity):
            bad = indices[(indices < 0) | (indices >= self.capacity)][0]
            raise ReplayError(f"leaf index {bad} outside [0, {self.capacity})")
        return indices

    def update(self, indices: np.ndarray, values: np.ndarray) -> None:
        """Set leaves ``indices`` to ``values`` and refresh their ancestors, level by level.

        Args:
            indices: Leaf indices in [0, capacity), any shape; repeated indices keep the last value.
            values: One value per index (broadcastable).
        """
        indices = self._check(indices)
        if indices.size == 0:
            return
        values = np.broadcast_to(np.asarray(values, dtype=np.float64).reshape(-1), indices.shape)
        indices, values = _last_occurrence(indices, values)
        nodes = indices + self.size
        self.nodes[nodes] = values
        for _ in range(self.depth):
            nodes = np.unique(nodes >> 1)
            self.nodes[nodes] = self._combine(self.nodes[2 * nodes], self.nodes[2 * nodes + 1])

    def __getitem__(self, indices: np.ndarray) -> np.ndarray:
        return self.nodes[self._check(indices) + self.size]

    def values(self) -> np.ndarray:
        """All ``capacity`` leaf values (a view)."""
        return self.nodes[self.size : self.size + self.capacity]


class SumTree(_SegmentTree):
    """Sum-tree over non-negative priorities with batched prefix-sum search."""

    _neutral = 0.0

    def _combine(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        return left + right

    def update(self, indices: np.ndarray, values: np.ndarray) -> None:
        """Set leaf priorities (must be finite and >= 0); see ``_SegmentTree.update``."""
        values = np.asarray(values, dtype=np.float64)
        if values.size and (not np.all(np.isfinite(values)) or values.min() < 0):
            raise ReplayError(f"priorities must be finite and >= 0, got min {values.min()!r}")
        super().update(indices, values)

    @property
    def total(self) -> float:
        """Sum of all leaves."""
        return float(self.nodes[1])

    def find_prefix(self, mass: np.ndarray) -> np.ndarray:
        """For each ``mass`` in [0, total), the leaf ``i`` with ``sum(p[:i]) <= mass < sum(p[:i + 1])``.

        The descent never enters a subtree whose sum is 0, so a leaf with priority 0 (an unfilled slot) is never
        returned, even when rounding puts ``mass`` at or past the total.

        Args:
            mass: Array of prefix masses.

        Returns:
            Leaf indices, same shape as ``mass``.
        """
        if self.total <= 0:
            raise ReplayError("cannot sample from a sum-tree whose total priority is 0 (empty buffer)")
        mass = np.asarray(mass, dtype=np.float64).copy()
        node = np.ones(mass.shape, dtype=np.int64)
        for _ in range(self.depth):
            left = 2 * node
            left_sum = self.nodes[left]
            go_right = (mass >= left_sum) & (self.nodes[left + 1] > 0)
            mass = np.where(go_right, mass - left_sum, mass)
            node = np.where(go_right, left + 1, left)
        return node - self.size

    def sample_stratified(self, batch_size: int, rng: np.random.Generator) -> np.ndarray:
        """Stratified sampling: split the total mass into ``batch_size`` equal segments, one uniform draw each.

        Args:
            batch_size: Number of leaves to draw.
            rng: Random generator.

        Returns:
            ``batch_size`` leaf indices; leaf ``i`` is drawn with probability ``p_i / total`` (marginally).
        """
        segment = self.total / batch_size
        mass = (np.arange(batch_size) + rng.random(batch_size)) * segment
        return self.find_prefix(mass)


class MinTree(_SegmentTree):
    """Min-tree: the smallest leaf in O(1); empty leaves are +inf."""

    _neutral = np.inf

    def _combine(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        return np.minimum(left, right)

    @property
    def min(self) -> float:
        """Smallest leaf (+inf when every leaf is empty)."""
        return float(self.nodes[1])
