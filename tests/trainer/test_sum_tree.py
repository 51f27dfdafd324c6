"""Sum-tree and min-tree: exact totals and prefix search, sampling frequencies, filled slots only, batching."""

import numpy as np
import pytest
from scipy import stats

from zarm_envs.trainer.errors import ReplayError
from zarm_envs.trainer.prioritized import ProportionalPrioritizer
from zarm_envs.trainer.sum_tree import MinTree, SumTree, last_occurrence, row_sums


@pytest.mark.parametrize("branching", [2, 16])
@pytest.mark.parametrize("capacity", [1, 2, 5, 8, 17, 1000])
def test_totals_and_prefix_search_are_exact(capacity, branching):
    rng = np.random.default_rng(capacity)
    p = rng.integers(0, 10, size=capacity).astype(float)  # small integers: every partial sum is exact
    p[0] = max(p[0], 1.0)
    tree = SumTree(capacity, branching)
    tree.update(np.arange(capacity), p)
    assert tree.total == p.sum()
    np.testing.assert_array_equal(tree.values(), p)
    cum = np.concatenate([[0.0], np.cumsum(p)])
    # every integer and half-integer mass in [0, total): leaf i with cum[i] <= m < cum[i + 1]
    mass = np.arange(0, p.sum(), 0.5)
    expected = np.searchsorted(cum, mass, side="right") - 1
    np.testing.assert_array_equal(tree.find_prefix(mass), expected)
    minimum = MinTree(capacity, block=branching)
    minimum.update(np.arange(capacity), p)
    assert minimum.min == p.min()


def test_stratified_sampling_frequencies_are_proportional_chi_square():
    rng = np.random.default_rng(0)
    p = np.array([1.0, 2.0, 3.0, 4.0, 0.5, 10.0, 0.0, 7.5, 0.25, 1.0, 5.0])
    tree = SumTree(len(p))
    tree.update(np.arange(len(p)), p)
    counts = np.zeros(len(p))
    for _ in range(400):
        np.add.at(counts, tree.sample_stratified(256, rng), 1)
    assert counts[6] == 0  # zero priority: never drawn
    mask = p > 0
    expected = p[mask] / p.sum() * counts.sum()
    result = stats.chisquare(counts[mask], expected)
    assert result.pvalue > 1e-3, result


@pytest.mark.parametrize("branching", [2, 16])
def test_never_returns_an_unfilled_slot_even_at_the_total(branching):
    tree = SumTree(1000, branching)
    tree.update(np.arange(3), [0.1, 0.2, 0.3])  # leaves 3..999 empty
    total = tree.total
    masses = np.array([0.0, total * (1 - 1e-16), total, total * 1.0000001, np.nextafter(total, np.inf), 1e9])
    assert set(tree.find_prefix(masses)) <= {0, 1, 2}
    samples = tree.sample_stratified(4096, np.random.default_rng(1))
    assert samples.min() >= 0 and samples.max() <= 2


def test_never_returns_an_unfilled_slot_across_wraparound():
    # 7 slots, written 3 at a time as a ring: after wraparound every slot is filled exactly once per pass.
    rng = np.random.default_rng(2)
    capacity = 7
    prio = ProportionalPrioritizer(capacity, alpha=0.6)
    written: set[int] = set()
    next_slot = 0
    for step in range(12):
        new = (next_slot + np.arange(3)) % capacity
        next_slot = (next_slot + 3) % capacity
        prio.add(new)
        written.update(new.tolist())
        idx, w = prio.sample(64, rng)
        assert set(idx.tolist()) <= written, (step, sorted(written), idx)
        assert np.all((w > 0) & (w <= 1.0 + 1e-6))
        prio.update(idx, rng.random(64) * 3)
    assert written == set(range(capacity))


@pytest.mark.parametrize("branching", [2, 16])
def test_batched_update_equals_sequential_updates_including_duplicates(branching):
    rng = np.random.default_rng(3)
    for tree_cls, state in ((SumTree, lambda t: t.levels), (MinTree, lambda t: [t.leaves, t.block_min])):
        batched, sequential = tree_cls(300, branching), tree_cls(300, branching)
        init = rng.random(300)
        batched.update(np.arange(300), init)
        for i in range(300):
            sequential.update(np.array([i]), init[i : i + 1])
        for lb, ls in zip(state(batched), state(sequential)):
            np.testing.assert_array_equal(lb, ls)
        for _ in range(20):
            idx = rng.integers(0, 300, size=64)  # duplicates included: the last write wins
            val = rng.random(64)
            batched.update(idx, val)
            for i, v in zip(idx, val):
                sequential.update(np.array([i]), np.array([v]))
            for lb, ls in zip(state(batched), state(sequential)):
                np.testing.assert_array_equal(lb, ls)


def test_sum_tree_nodes_stay_exact_sums_of_their_children_after_many_batches():
    # Parents are recomputed from their children, never patched by differences: no drift to bound.
    rng = np.random.default_rng(4)
    tree = SumTree(5000)
    for _ in range(2000):
        tree.update(rng.integers(0, 5000, size=256), rng.random(256) * 10.0 ** rng.integers(-6, 4))
    for parent, children in zip(tree.levels[:-1], tree.levels[1:]):
        np.testing.assert_array_equal(parent, row_sums(children.reshape(-1, tree.k)))
    assert np.isclose(tree.total, tree.values().sum(), rtol=1e-12)


@pytest.mark.parametrize("block", [1, 4, 32])
def test_min_tree_is_exact_when_writes_raise_the_minimum(block):
    # Every batch overwrites the current minimum with something larger (the re-scanned case) and also writes
    # fresh values elsewhere; the root must always equal the minimum over the leaves.
    rng = np.random.default_rng(5)
    tree = MinTree(1000, block=block)
    tree.update(np.arange(600), rng.random(600))  # leaves 600..999 empty (+inf)
    leaves = np.full(1000, np.inf)
    leaves[:600] = tree.values()[:600]
    for _ in range(300):
        idx = np.concatenate([[int(np.argmin(leaves))], rng.integers(0, 1000, size=15)])
        val = rng.random(16) + rng.random() * (idx == idx[0])
        tree.update(idx, val)
        for i, v in zip(idx, val):
            leaves[i] = v
        assert tree.min == leaves.min()
        np.testing.assert_array_equal(tree.values(), leaves)


def test_last_occurrence_keeps_the_last_write_sorted_or_not():
    for idx in (np.array([1, 1, 2, 5, 5, 5, 9]), np.array([5, 1, 9, 5, 1, 2, 5])):
        val = np.arange(idx.size, dtype=float)
        unique, kept = last_occurrence(idx, val)
        expected = {int(i): float(v) for i, v in zip(idx, val)}  # dict: the last write wins
        assert dict(zip(unique.tolist(), kept.tolist())) == expected
        assert unique.tolist() == sorted(expected)


def test_stratified_samples_come_out_sorted():
    rng = np.random.default_rng(6)
    tree = SumTree(100_000)
    tree.update(np.arange(0, 100_000, 3), rng.random(33_334))
    leaves = tree.sample_stratified(256, rng)
    assert np.all(np.diff(leaves) >= 0) and np.all(leaves % 3 == 0)


def test_bad_input_is_refused_with_the_value():
    tree = SumTree(4)
    with pytest.raises(ReplayError, match="leaf index 4 outside"):
        tree.update(np.array([4]), np.array([1.0]))
    with pytest.raises(ReplayError, match="finite and >= 0"):
        tree.update(np.array([0]), np.array([-1.0]))
    with pytest.raises(ReplayError, match="total priority is 0"):
        tree.sample_stratified(4, np.random.default_rng(0))
