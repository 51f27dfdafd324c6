"""Rank-based and proportional prioritization: power law, IS weights on hand examples, max priority."""

import numpy as np
import pytest
from scipy import stats

from zarm_envs.trainer.errors import ReplayError
from zarm_envs.trainer.prioritized import ProportionalPrioritizer, RankPrioritizer, UniformPrioritizer, make_prioritizer


def test_rank_sampling_follows_the_power_law_chi_square():
    rng = np.random.default_rng(0)
    n, alpha = 50, 0.7
    prio = RankPrioritizer(200, alpha=alpha)  # 150 slots never filled
    prio.add(np.arange(n))
    prio.update(np.arange(n), rng.random(n))
    ranks = np.concatenate([prio.sample_ranks(128, rng) for _ in range(500)])
    assert ranks.min() >= 0 and ranks.max() < n
    counts = np.bincount(ranks, minlength=n)
    law = np.arange(1, n + 1, dtype=float) ** -alpha
    result = stats.chisquare(counts, law / law.sum() * counts.sum())
    assert result.pvalue > 1e-3, result


def test_rank_order_is_by_td_error_descending_and_new_transitions_come_first():
    prio = RankPrioritizer(10, alpha=1.0, sort_every=1)
    prio.add(np.arange(4))
    prio.update(np.arange(4), np.array([0.5, 3.0, 1.0, 2.0]))
    prio.sample_ranks(4, np.random.default_rng(0))  # triggers the sort
    np.testing.assert_array_equal(prio._order, [1, 3, 2, 0])
    prio.add(np.array([7]))  # enters with the max priority seen (3.0 + eps): shares the top
    prio.sample_ranks(4, np.random.default_rng(0))
    assert set(prio._order[:2].tolist()) == {1, 7}


def test_rank_is_weights_match_the_formula_on_a_hand_example():
    # N = 4, alpha = 1: P(r) = (1/r) / (1 + 1/2 + 1/3 + 1/4) = (1/r) / (25/12).
    # w(r) = (N P(r))^-beta / max_j (N P(j))^-beta = (P(r) / P(4))^-beta = (r / 4)^beta; beta = 0.5:
    # ranks 1..4 -> 0.5, 0.70711, 0.86603, 1.0
    prio = RankPrioritizer(4, alpha=1.0)
    prio.beta = 0.5
    prio.add(np.arange(4))
    prio.update(np.arange(4), np.array([4.0, 3.0, 2.0, 1.0]))  # transition i has rank i + 1
    prio._dirty = True
    idx, w = prio.sample(4000, np.random.default_rng(0))
    hand = {0: 0.5, 1: 0.70711, 2: 0.86603, 3: 1.0}
    for i, expected in hand.items():
        np.testing.assert_allclose(w[idx == i], expected, rtol=1e-4)
    p = (1 / np.arange(1, 5)) / (25 / 12)
    np.testing.assert_allclose(np.bincount(idx, minlength=4) / 4000, p, atol=1e-3)  # stratified: nearly exact


def test_proportional_is_weights_match_the_formula_on_a_hand_example():
    # priorities |delta| + eps = 1, 4, 9 (eps 0), alpha = 0.5 -> p^alpha = 1, 2, 3; P = 1/6, 2/6, 3/6.
    # w = (N P)^-beta / max = (p^alpha / min p^alpha)^-beta; beta = 1 -> 1, 1/2, 1/3.
    prio = ProportionalPrioritizer(8, alpha=0.5, eps=0.0)
    prio.beta = 1.0
    prio.add(np.arange(3))
    prio.update(np.arange(3), np.array([1.0, 4.0, 9.0]))
    np.testing.assert_allclose(prio.probabilities(np.arange(3)), [1 / 6, 2 / 6, 3 / 6])
    idx, w = prio.sample(600, np.random.default_rng(0))
    assert set(idx.tolist()) == {0, 1, 2}
    for i, expected in {0: 1.0, 1: 0.5, 2: 1 / 3}.items():
        np.testing.assert_allclose(w[idx == i], expected, rtol=1e-6)


def test_new_transitions_enter_with_the_maximum_priority():
    prio = ProportionalPrioritizer(8, alpha=1.0, eps=0.0)
    prio.add(np.arange(2))
    prio.update(np.arange(2), np.array([5.0, 0.5]))
    prio.add(np.array([2]))
    assert prio.sum_tree[np.array([2])][0] == 5.0
    # |delta| is not clipped to 1: a large error gives a large priority
    prio.update(np.array([0]), np.array([40.0]))
    assert prio.max_priority == 40.0


def test_uniform_and_factory():
    rng = np.random.default_rng(0)
    uni = make_prioritizer("her", 10, 0.6, 1e-6, 40)
    assert isinstance(uni, UniformPrioritizer)
    with pytest.raises(ReplayError, match="empty"):
        uni.sample(4, rng)
    uni.add(np.array([3, 4]))
    idx, w = uni.sample(100, rng)
    assert set(idx.tolist()) == {3, 4} and np.all(w == 1)
    with pytest.raises(ReplayError, match="unknown replay 'per'"):
        make_prioritizer("per", 10, 0.6, 1e-6, 40)


@pytest.mark.parametrize("kind", ["her", "pher-prop", "pher-rank"])
def test_state_round_trip_gives_the_same_samples(kind):
    a = make_prioritizer(kind, 20, 0.6, 1e-6, 3)
    a.add(np.arange(12))
    a.update(np.arange(12), np.linspace(0, 2, 12))
    a.beta = 0.7
    b = make_prioritizer(kind, 20, 0.6, 1e-6, 3)
    b.load_state_dict(a.state_dict())
    b.beta = 0.7
    ia, wa = a.sample(32, np.random.default_rng(5))
    ib, wb = b.sample(32, np.random.default_rng(5))
    np.testing.assert_array_equal(ia, ib)
    np.testing.assert_array_equal(wa, wb)


def test_rank_merge_keeps_the_order_sorted_and_complete():
    # Re-sorting only what moved since the last sort must give a full descending order of the filled slots.
    rng = np.random.default_rng(7)
    prio = RankPrioritizer(5000, alpha=0.6, sort_every=4)
    prio.add(np.arange(3000))
    prio.update(np.arange(3000), rng.random(3000))
    checked = 0
    for step in range(60):
        if step % 10 == 0:
            prio.add(3000 + (np.arange(50) + 50 * (step // 10)) % 2000)  # new slots, with ties at the top
        idx, _ = prio.sample(64, rng)
        if prio._updates_since_sort == 0:  # this sample re-sorted (merged) the ranks
            order = prio._order
            np.testing.assert_array_equal(np.sort(order), np.flatnonzero(prio.priority > 0))  # each slot once
            p = prio.priority[order]
            assert np.all(p[:-1] >= p[1:]), step  # descending
            np.testing.assert_array_equal(prio._order_key, -p)
            checked += 1
        prio.update(idx, rng.random(64) * rng.choice([0.01, 1.0, 100.0]))
    assert checked >= 15


@pytest.mark.parametrize("cls", [ProportionalPrioritizer, RankPrioritizer])
def test_a_negative_priority_offset_is_refused(cls):
    with pytest.raises(ReplayError, match="priority eps must be >= 0, got -1.0"):
        cls(8, eps=-1.0)  # |delta| - 1 would make priorities, and the sum-tree's total, NaN
