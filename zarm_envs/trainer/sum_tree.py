"""Sum-tree and min-tree with batched, vectorised sampling and updates (16-ary, array per level).

A tree over ``capacity`` leaves is stored as one numpy array per level: level 0 is the root, level ``d``
has ``K**d`` nodes, and the children of node ``i`` on level ``d`` are nodes ``K*i .. K*i + K - 1`` on level
``d + 1`` (so ``levels[d + 1].reshape(-1, K)[i]`` is the row of its children). With ``K = 16`` a 1M-slot
tree is 5 levels deep. Every operation handles a whole batch at once and costs a few numpy calls per level;
there is no per-sample Python loop. (A binary tree would need 20 levels, and at batch 256 the cost is the
number of numpy calls, not arithmetic.)

Empty (never written) leaves hold 0 in the sum-tree and +inf in the min-tree, so they carry no sampling mass
and never enter the minimum used to normalise importance-sampling weights.
"""

from __future__ import annotations

import numpy as np

from zarm_envs.trainer.errors import ReplayError

BRANCHING = 16
FLAT_NODES = 4096
RECOMPUTE_NODES = 256
"""Levels of at most this many nodes are recomputed whole on an update (fewer calls than gather + scatter)."""
"""Levels of at most this many nodes are searched with one prefix sum + searchsorted."""


def fold(rows: np.ndarray, combine) -> np.ndarray:
    """Reduce each row (width a power of two) by combining its halves: log2(width) vectorised calls.

    numpy's own ``reduce(axis=1)`` loops over the rows inside C, one short inner loop per row, which at a batch
    of 256 rows of 16 is several times slower than these few whole-array calls.
    """
    while rows.shape[1] > 1:
        half = rows.shape[1] // 2
        rows = combine(rows[:, :half], rows[:, half:])
    return rows[:, 0]


def last_occurrence(indices: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Deduplicate a batch keeping the last value written to each index (as a sequential loop would)."""
    unique, first_in_reversed = np.unique(indices[::-1], return_index=True)
    return unique, values[::-1][first_in_reversed]


class _SegmentTree:
    """Shared layout and batched update of the sum- and min-trees."""

    _neutral: float = 0.0

    def __init__(self, capacity: int, branching: int = BRANCHING) -> None:
        if capacity < 1:
            raise ReplayError(f"tree capacity must be >= 1, got {capacity}")
        if branching < 2 or branching & (branching - 1):
            raise ReplayError(f"tree branching must be a power of two >= 2, got {branching}")
        self.capacity = int(capacity)
        self.k = int(branching)
        self.depth = 1
        while self.k**self.depth < self.capacity:
            self.depth += 1
        self.levels = [np.full(self.k**d, self._neutral, dtype=np.float64) for d in range(self.depth + 1)]

    def _reduce(self, rows: np.ndarray) -> np.ndarray:
        """Combine each row of children into its parent's value."""
        raise NotImplementedError

    def check_indices(self, indices: np.ndarray) -> np.ndarray:
        indices = np.asarray(indices, dtype=np.int64).reshape(-1)
        if indices.size and (indices.min() < 0 or indices.max() >= self.capacity):
            bad = indices[(indices < 0) | (indices >= self.capacity)][0]
            raise ReplayError(f"leaf index {bad} outside [0, {self.capacity})")
        return indices

    def update(self, indices: np.ndarray, values: np.ndarray) -> None:
        """Set leaves ``indices`` to ``values`` and refresh their ancestors, one level at a time.

        Args:
            indices: Leaf indices in [0, capacity), any shape; repeated indices keep the last value.
            values: One value per index (broadcastable).
        """
        indices = self.check_indices(indices)
        if indices.size == 0:
            return
        values = np.broadcast_to(np.asarray(values, dtype=np.float64).reshape(-1), indices.shape)
        self.write_unique(*last_occurrence(indices, values))

    def write_unique(self, nodes: np.ndarray, values: np.ndarray) -> None:
        """``update`` for leaf indices already checked and free of duplicates."""
        self.levels[self.depth][nodes] = values
        shift = self.k.bit_length() - 1
        for d in range(self.depth - 1, -1, -1):
            if self.levels[d].size <= RECOMPUTE_NODES:
                # Small levels: recomputing the whole level is fewer numpy calls than gather + scatter.
                self.levels[d][:] = self._reduce(self.levels[d + 1].reshape(-1, self.k))
                continue
            # Siblings share a parent, which then appears more than once; every write stores the same value
            # (its children are final), so no deduplication is needed.
            nodes = nodes >> shift
            self.levels[d][nodes] = self._reduce(self.levels[d + 1].reshape(-1, self.k)[nodes])

    def __getitem__(self, indices: np.ndarray) -> np.ndarray:
        return self.levels[self.depth][self.check_indices(indices)]

    def values(self) -> np.ndarray:
        """All ``capacity`` leaf values (a view)."""
        return self.levels[self.depth][: self.capacity]

    @property
    def root(self) -> float:
        """The root's value."""
        return float(self.levels[0][0])


class SumTree(_SegmentTree):
    """Sum-tree over non-negative priorities with batched prefix-sum search."""

    _neutral = 0.0

    def _reduce(self, rows: np.ndarray) -> np.ndarray:
        return fold(rows, np.add)

    def update(self, indices: np.ndarray, values: np.ndarray) -> None:
        """Set leaf priorities (finite, >= 0); see ``_SegmentTree.update``."""
        values = np.asarray(values, dtype=np.float64)
        if values.size and (not np.all(np.isfinite(values)) or values.min() < 0):
            raise ReplayError(f"priorities must be finite and >= 0, got min {values.min()!r}")
        super().update(indices, values)

    @property
    def total(self) -> float:
        """Sum of all leaves."""
        return self.root

    def find_prefix(self, mass: np.ndarray) -> np.ndarray:
        """For each ``mass`` in [0, total), the leaf ``i`` with ``sum(p[:i]) <= mass < sum(p[:i + 1])``.

        Never returns a leaf of priority 0 (an unfilled slot), even where rounding puts ``mass`` at or past
        the total: such a mass goes to the last leaf with positive priority on its path.

        Args:
            mass: Array of prefix masses.

        Returns:
            Leaf indices, same shape as ``mass``.
        """
        if self.total <= 0:
            raise ReplayError("cannot sample from a sum-tree whose total priority is 0 (empty buffer)")
        mass = np.array(mass, dtype=np.float64).reshape(-1)
        leaf = self._descend_fast(mass.copy())
        # Rounding can carry a mass at the very end of the filled range into an empty leaf: redo just those
        # with the guarded descent, which never enters a child of sum 0.
        empty = self.levels[self.depth][leaf] <= 0
        if empty.any():
            leaf[empty] = self._descend_guarded(mass[empty])
        return leaf

    def _descend_fast(self, mass: np.ndarray) -> np.ndarray:
        # The top levels in one step: a prefix sum over the widest level of at most FLAT_NODES nodes and one
        # searchsorted; then one K-wide step per level below it.
        top = max(d for d in range(self.depth + 1) if self.k**d <= FLAT_NODES)
        level = self.levels[top]
        cum = np.add.accumulate(level)
        node = np.minimum(np.searchsorted(cum, mass, side="right"), level.size - 1)
        mass -= cum[node] - level[node]
        return self._descend_rows(mass, node, top + 1, last=self.k - 1)

    def _descend_guarded(self, mass: np.ndarray) -> np.ndarray:
        return self._descend_rows(mass, np.zeros(mass.shape, dtype=np.int64), 1, last=None)

    def _descend_rows(self, mass: np.ndarray, node: np.ndarray, first_level: int, last) -> np.ndarray:
        """From ``node`` on level first_level - 1 down to the leaves, one batched K-wide step per level.

        ``last=None`` guards every step: a mass past the last child, or into trailing empty children, goes to
        the last child with positive sum.
        """
        rows = np.arange(mass.size)
        for d in range(first_level, self.depth + 1):
            children = self.levels[d].reshape(-1, self.k)[node]
            cum = np.add.accumulate(children, axis=1)
            child = fold((cum <= mass[:, None]).view(np.int8), np.add).astype(np.int64)
            bound = self.k - 1 - np.argmax(children[:, ::-1] > 0, axis=1) if last is None else last
            np.minimum(child, bound, out=child)
            mass -= cum[rows, child] - children[rows, child]  # mass before this child
            node = node * self.k + child
        return node

    def sample_stratified(self, batch_size: int, rng: np.random.Generator) -> np.ndarray:
        """Stratified sampling: split the total mass into ``batch_size`` equal segments, one uniform draw each.

        Args:
            batch_size: Number of leaves to draw.
            rng: Random generator.

        Returns:
            ``batch_size`` leaf indices; leaf ``i`` is drawn with probability ``p_i / total`` (marginally).
        """
        segment = self.total / batch_size
        return self.find_prefix((np.arange(batch_size) + rng.random(batch_size)) * segment)


class MinTree(_SegmentTree):
    """Min-tree: the smallest leaf in O(1); empty leaves are +inf."""

    _neutral = np.inf

    def _reduce(self, rows: np.ndarray) -> np.ndarray:
        return fold(rows, np.minimum)

    @property
    def min(self) -> float:
        """Smallest leaf (+inf when every leaf is empty)."""
        return self.root
