"""Sum-tree and min-tree with batched, vectorised sampling and updates.

Sum-tree: a K-ary tree (K = 16 by default) stored as one numpy array per level: level 0 is the root, level
``d`` has ``K**d`` nodes, and the children of node ``i`` on level ``d`` are nodes ``K*i .. K*i + K - 1`` on
level ``d + 1`` (so ``levels[d + 1].reshape(-1, K)[i]`` is the row of its children). A 1M-slot tree is 5
levels deep. Every operation handles a whole batch at once with a few numpy calls per level; there is no
per-sample Python loop. At a batch of 256 the cost is the number of numpy calls and how long their inner
loops are, not arithmetic, which decides the shape of the code:

* a parent is recomputed from its K children (``row_sums``: the same bits whether a node is refreshed alone
  or in a batch), never patched by a difference, so the tree never drifts and needs no rebuild;
* the descent gathers the 256 rows of children, forms their exclusive prefix sums with one matrix product
  (BLAS) in the transposed (K, 256) layout, and counts ``prefix <= mass`` down the columns, so every
  elementwise call runs one long inner loop instead of 256 short ones.

Min-tree: only its root (the smallest priority, for the importance-sampling weights) is ever read, so it is
two levels: blocks of ``block`` leaves (about sqrt(capacity), 1024 for 1M) and one minimum per block. A write
that lowers a block's minimum is one ``np.minimum.at``; only a block whose minimum was overwritten by a larger
value is re-scanned (for random writes about one block per 256-sample batch). The minimum is exact at all
times.

Empty (never written) leaves hold 0 in the sum-tree and +inf in the min-tree, so they carry no sampling mass
and never enter the minimum used to normalise importance-sampling weights.
"""

from __future__ import annotations

import numpy as np

from zarm_envs.trainer.errors import ReplayError

BRANCHING = 16
FLAT_NODES = 256
"""The descent starts with one prefix sum + searchsorted over the widest level of at most this many nodes."""
RECOMPUTE_NODES = 256
"""Levels of at most this many nodes are recomputed whole on an update (fewer calls than gather + scatter)."""


def row_sums(rows: np.ndarray) -> np.ndarray:
    """Sum of each row of a C-contiguous 2-D array; every row is summed by the same loop, so a row's sum does not
    depend on the other rows (a BLAS product with a vector of ones is faster still but not reproducible that
    way). ``einsum`` runs this about 2x faster than ``np.add.reduce(axis=1)``, which calls its inner loop once per
    16-element row."""
    return np.einsum("ij->i", rows)


def last_occurrence(indices: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Deduplicate a batch keeping the last value written to each index (as a sequential loop would).

    Sorted input (what stratified sampling returns) takes a short path without a sort.
    """
    if indices.size > 1 and bool(np.all(indices[1:] >= indices[:-1])):
        keep = np.empty(indices.size, dtype=bool)
        np.not_equal(indices[1:], indices[:-1], out=keep[:-1])
        keep[-1] = True
        return indices[keep], values[keep]
    unique, first_in_reversed = np.unique(indices[::-1], return_index=True)
    return unique, values[::-1][first_in_reversed]


def check_leaf_indices(indices: np.ndarray, capacity: int) -> np.ndarray:
    """Flat int64 copy-or-view of ``indices``; refuses any index outside [0, capacity)."""
    indices = np.asarray(indices, dtype=np.int64).reshape(-1)
    if indices.size and (indices.min() < 0 or indices.max() >= capacity):
        bad = indices[(indices < 0) | (indices >= capacity)][0]
        raise ReplayError(f"leaf index {bad} outside [0, {capacity})")
    return indices


_ARANGE = np.arange(4096, dtype=np.float64)


def _arange(n: int) -> np.ndarray:
    """0, 1, ..., n - 1 as float64 (a view of a shared table for the usual batch sizes)."""
    return _ARANGE[:n] if n <= _ARANGE.size else np.arange(n, dtype=np.float64)


class SumTree:
    """K-ary sum-tree over non-negative priorities with batched updates and prefix-sum search.

    Args:
        capacity: Number of leaves.
        branching: Children per node K (a power of two >= 2).
    """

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
        self.levels = [np.zeros(self.k**d, dtype=np.float64) for d in range(self.depth + 1)]
        # rows of children: _rows[d][i] = the children (on level d) of node i on level d - 1
        self._rows = [None] + [level.reshape(-1, self.k) for level in self.levels[1:]]
        self._shift = self.k.bit_length() - 1
        # Strictly lower triangle, transposed: _prefix_t @ children.T = exclusive prefix sums, (K, batch).
        self._prefix_t = np.tril(np.ones((self.k, self.k)), -1)
        self._top = max(d for d in range(self.depth + 1) if self.k**d <= FLAT_NODES)

    def check_indices(self, indices: np.ndarray) -> np.ndarray:
        """See ``check_leaf_indices``."""
        return check_leaf_indices(indices, self.capacity)

    def update(self, indices: np.ndarray, values: np.ndarray) -> None:
        """Set leaf priorities (finite, >= 0) and refresh their ancestors, one level at a time.

        Args:
            indices: Leaf indices in [0, capacity), any shape; repeated indices keep the last value.
            values: One value per index (broadcastable).
        """
        indices = self.check_indices(indices)
        if indices.size == 0:
            return
        values = np.broadcast_to(np.asarray(values, dtype=np.float64).reshape(-1), indices.shape)
        if not np.isfinite(values.sum()) or values.min() < 0:  # a NaN or inf anywhere makes the sum NaN or inf
            raise ReplayError(f"priorities must be finite and >= 0, got min {values.min()!r}")
        self.write_unique(*last_occurrence(indices, values))

    def write_unique(self, nodes: np.ndarray, values: np.ndarray) -> None:
        """``update`` for leaf indices already checked and free of duplicates (values already checked)."""
        self.levels[self.depth][nodes] = values
        for d in range(self.depth - 1, -1, -1):
            if self.levels[d].size <= RECOMPUTE_NODES:
                # Small levels: recomputing the whole level is fewer numpy calls than gather + scatter.
                self.levels[d][:] = row_sums(self._rows[d + 1])
                continue
            # Siblings share a parent, which then appears more than once; every write stores the same value
            # (its children are final), so no deduplication is needed.
            nodes = nodes >> self._shift
            self.levels[d][nodes] = row_sums(self._rows[d + 1].take(nodes, axis=0))

    def __getitem__(self, indices: np.ndarray) -> np.ndarray:
        return self.levels[self.depth][self.check_indices(indices)]

    def values(self) -> np.ndarray:
        """All ``capacity`` leaf values (a view)."""
        return self.levels[self.depth][: self.capacity]

    @property
    def total(self) -> float:
        """Sum of all leaves."""
        return float(self.levels[0][0])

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
        # Rounding can carry a mass at the very end of the filled range (or at the edge of a run of empty
        # leaves) into an empty leaf: redo just those with the guarded descent, which never enters a child of
        # sum 0.
        empty = self.levels[self.depth][leaf] <= 0
        if empty.any():
            leaf[empty] = self._descend_guarded(mass[empty])
        return leaf

    def _descend_fast(self, mass: np.ndarray) -> np.ndarray:
        # The top levels in one step: a prefix sum over the widest level of at most FLAT_NODES nodes and one
        # searchsorted; then one K-wide step per level below it.
        level = self.levels[self._top]
        cum = np.add.accumulate(level)
        node = np.minimum(np.searchsorted(cum, mass, side="right"), level.size - 1)
        mass -= cum[node] - level[node]
        batch = mass.size
        columns = np.arange(batch)
        below = np.empty((self.k - 1, batch), dtype=np.int8)
        for d in range(self._top + 1, self.depth + 1):
            children = self._rows[d].take(node, axis=0)  # (batch, K)
            before = self._prefix_t @ children.T  # (K, batch): mass of the children left of each child
            # child = number of children j >= 1 whose left mass is <= mass (zero-mass children are skipped)
            np.less_equal(before[1:], mass, out=below)
            child = np.add.reduce(below, axis=0, dtype=np.int64)
            mass -= before.reshape(-1).take(child * batch + columns)
            node *= self.k
            node += child
        return node

    def _descend_guarded(self, mass: np.ndarray) -> np.ndarray:
        """Root to leaves, one K-wide step per level; a mass past the last child, or into trailing empty
        children, goes to the last child with positive sum."""
        node = np.zeros(mass.shape, dtype=np.int64)
        rows = np.arange(mass.size)
        for d in range(1, self.depth + 1):
            children = self._rows[d][node]
            cum = np.add.accumulate(children, axis=1)
            child = np.count_nonzero(cum <= mass[:, None], axis=1)
            bound = self.k - 1 - np.argmax(children[:, ::-1] > 0, axis=1)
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
            ``batch_size`` leaf indices in ascending order; leaf ``i`` is drawn with probability
            ``p_i / total`` (marginally).
        """
        mass = rng.random(batch_size)
        mass += _arange(batch_size)
        mass *= self.total / batch_size
        return self.find_prefix(mass)


class MinTree:
    """Two-level min-tree (blocks of leaves, one minimum per block): the smallest leaf, exact, cheaply.

    Args:
        capacity: Number of leaves.
        block: Leaves per block (a power of two); default the power of two nearest sqrt(capacity).
    """

    def __init__(self, capacity: int, block: int | None = None) -> None:
        if capacity < 1:
            raise ReplayError(f"tree capacity must be >= 1, got {capacity}")
        if block is None:
            block = 1 << max(0, round(np.log2(capacity) / 2))
        if block < 1 or block & (block - 1):
            raise ReplayError(f"min-tree block must be a power of two >= 1, got {block}")
        self.capacity = int(capacity)
        self.block = int(block)
        self._shift = self.block.bit_length() - 1
        n_blocks = -(-self.capacity // self.block)
        self.leaves = np.full(n_blocks * self.block, np.inf)
        self._rows = self.leaves.reshape(n_blocks, self.block)
        self.block_min = np.full(n_blocks, np.inf)

    def check_indices(self, indices: np.ndarray) -> np.ndarray:
        """See ``check_leaf_indices``."""
        return check_leaf_indices(indices, self.capacity)

    def update(self, indices: np.ndarray, values: np.ndarray) -> None:
        """Set leaves ``indices`` to ``values`` (repeated indices keep the last value)."""
        indices = self.check_indices(indices)
        if indices.size == 0:
            return
        values = np.broadcast_to(np.asarray(values, dtype=np.float64).reshape(-1), indices.shape)
        self.write_unique(*last_occurrence(indices, values))

    def write_unique(self, nodes: np.ndarray, values: np.ndarray) -> None:
        """``update`` for leaf indices already checked and free of duplicates."""
        old = self.leaves[nodes]
        self.leaves[nodes] = values
        blocks = nodes >> self._shift
        # A block's minimum can only rise where a leaf that held it got a larger value: re-scan just those.
        # Everywhere else the new minimum is min(old minimum, the values written into the block).
        rising = (old == self.block_min[blocks]) & (values > old)
        np.minimum.at(self.block_min, blocks, values)
        if rising.any():
            stale = blocks[rising]
            self.block_min[stale] = np.minimum.reduce(self._rows[stale], axis=1)

    def __getitem__(self, indices: np.ndarray) -> np.ndarray:
        return self.leaves[self.check_indices(indices)]

    def values(self) -> np.ndarray:
        """All ``capacity`` leaf values (a view)."""
        return self.leaves[: self.capacity]

    @property
    def min(self) -> float:
        """Smallest leaf (+inf when every leaf is empty)."""
        return float(self.block_min.min())
