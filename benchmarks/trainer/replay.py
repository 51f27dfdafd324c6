"""Replay speed: sample + priority update of a 256 batch from a 1M-slot tree, vectorised vs per-sample loop.

Both trees hold the same 1M random priorities. One "step" = stratified sampling of 256 leaves, reading their
priorities (and the min for IS weights), then writing 256 new priorities. The loop tree is the textbook
version: a Python loop over the batch, each sample descending the tree and each update walking to the root.
The three are timed in alternating rounds (so a change of machine load hits all of them alike); the table
gives the median over the rounds of each one's time per step and of the per-round speed-up.

    python -m benchmarks.trainer.replay              # 1M slots, batch 256
    python -m benchmarks.trainer.replay --slots 100000 --steps 200
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from zarm_envs.trainer.prioritized import ProportionalPrioritizer, RankPrioritizer


class LoopSumTree:
    """Per-sample Python sum-tree + min-tree (array layout: root 1, children 2i, 2i + 1)."""

    def __init__(self, capacity: int) -> None:
        self.size = 1 << (capacity - 1).bit_length()
        self.sum = np.zeros(2 * self.size)
        self.min = np.full(2 * self.size, np.inf)

    def update(self, i: int, p: float) -> None:
        """Set leaf i's priority and walk to the root."""
        node = i + self.size
        self.sum[node] = p
        self.min[node] = p
        node //= 2
        while node >= 1:
            self.sum[node] = self.sum[2 * node] + self.sum[2 * node + 1]
            self.min[node] = min(self.min[2 * node], self.min[2 * node + 1])
            node //= 2

    def find(self, mass: float) -> int:
        """The leaf whose cumulative-sum interval holds `mass`."""
        node = 1
        while node < self.size:
            left = 2 * node
            if mass < self.sum[left]:
                node = left
            else:
                mass -= self.sum[left]
                node = left + 1
        return node - self.size

    def sample(self, batch: int, rng: np.random.Generator, beta: float) -> tuple[list[int], list[float]]:
        """Stratified sample of `batch` leaves and their IS weights, one descent per sample."""
        segment = self.sum[1] / batch
        idx, weights = [], []
        for k in range(batch):
            i = self.find((k + rng.random()) * segment)
            idx.append(i)
            weights.append((self.sum[i + self.size] / self.min[1]) ** -beta)
        return idx, weights


def time_steps(step: Callable[[], None], n: int) -> float:
    """Mean seconds of `step()` over `n` calls after one warm-up call."""
    step()  # warm-up
    t0 = time.perf_counter()
    for _ in range(n):
        step()
    return (time.perf_counter() - t0) / n


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--slots", type=int, default=1_000_000)
    parser.add_argument("--batch", type=int, default=256)
    parser.add_argument("--steps", type=int, default=200, help="steps per round (the loop tree: a tenth)")
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    priorities = rng.random(args.slots) + 1e-3
    alpha, beta = 0.6, 0.5

    fast = ProportionalPrioritizer(args.slots, alpha=alpha)
    fast.sum_tree.update(np.arange(args.slots), priorities**alpha)
    fast.min_tree.update(np.arange(args.slots), priorities**alpha)
    fast.beta = beta

    def fast_step() -> None:
        idx, _ = fast.sample(args.batch, rng)
        fast.update(idx, rng.random(args.batch))

    rank = RankPrioritizer(args.slots, alpha=alpha, sort_every=40)
    rank.add(np.arange(args.slots))
    rank.priority[:] = priorities
    rank.sample(args.batch, rng)  # the first sort, from scratch, outside the timing
    rank.beta = beta

    def rank_step() -> None:
        idx, _ = rank.sample(args.batch, rng)
        rank.update(idx, rng.random(args.batch))

    t0 = time.perf_counter()
    slow = LoopSumTree(args.slots)
    slow.sum[slow.size:slow.size + args.slots] = priorities**alpha  # bulk build, then the loop operations
    slow.min[slow.size:slow.size + args.slots] = priorities**alpha
    for level_start in (slow.size >> k for k in range(1, slow.size.bit_length())):
        nodes = np.arange(level_start, 2 * level_start)
        slow.sum[nodes] = slow.sum[2 * nodes] + slow.sum[2 * nodes + 1]
        slow.min[nodes] = np.minimum(slow.min[2 * nodes], slow.min[2 * nodes + 1])
    build_s = time.perf_counter() - t0

    def slow_step() -> None:
        idx, _ = slow.sample(args.batch, rng, beta)
        for i, p in zip(idx, rng.random(args.batch)):
            slow.update(i, (p + 1e-6) ** alpha)

    times: dict[str, list[float]] = {"fast": [], "rank": [], "slow": []}
    for _ in range(args.rounds):
        times["fast"].append(time_steps(fast_step, args.steps))
        times["rank"].append(time_steps(rank_step, args.steps))
        times["slow"].append(time_steps(slow_step, max(5, args.steps // 10)))
    t_fast, t_rank, t_slow = (float(np.median(times[k])) for k in ("fast", "rank", "slow"))
    up_fast = float(np.median(np.divide(times["slow"], times["fast"])))
    up_rank = float(np.median(np.divide(times["slow"], times["rank"])))
    rounds = ", ".join(f"{s / f:.1f}x" for s, f in zip(times["slow"], times["fast"]))
    print(f"slots {args.slots}, batch {args.batch}, {args.rounds} rounds (loop tree built in {build_s:.2f} s)")
    print("| tree | sample + update of one batch [ms] | speed-up vs loop (median of rounds) |")
    print("|---|---|---|")
    print(f"| per-sample Python loop sum/min-tree | {t_slow * 1e3:.2f} | 1.0x |")
    print(f"| vectorised sum/min-tree (pher-prop) | {t_fast * 1e3:.3f} | {up_fast:.1f}x |")
    print(f"| rank-based, re-sorted every 40 updates, amortised (pher-rank) | {t_rank * 1e3:.3f} | {up_rank:.1f}x |")
    print(f"pher-prop speed-up per round: {rounds}")


if __name__ == "__main__":
    main()
