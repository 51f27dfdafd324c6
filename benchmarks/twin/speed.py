"""Speed of the Z-Arm envs (mink IK included) against the anchor FetchPush-v4, side by side.

    python -m benchmarks.twin.speed [--steps 3000] [--repeats 3] [--rounds 3] [--concurrent]
    python -m benchmarks.twin.speed --interleaved [--chunk 500] [--cycles 20]

The anchor runs in its own venv (benchmarks/.anchor-venv, built on first use, or ZARM_ANCHOR_VENV). Each round
runs the anchor FetchPush-v4 and then ours on the same machine (seeded random actions, resets included, median
of the repeats), and the ratio is taken within the round, so load that changes between rounds cancels out. With
--concurrent, each round instead runs the anchor and one Z-Arm env at the same time, one process per core (a
2-core machine), so both see the same machine state; do not run anything else meanwhile. Printed: every round's
ratios, then the median round with the IK time per step, the IK iterations per step, the IK residual (median and
p99) over the random rollout, and the time of one IK iteration on 200 of the rollout's states: `mink.solve_ik`
against our assembly of the same QP.

With --interleaved, two long-lived worker processes (the anchor's and ours) take turns, one chunk of
steps at a time: anchor FetchPush-v4, then one Z-Arm env, then the anchor again before the next Z-Arm
env, and so on for --cycles cycles. Each Z-Arm chunk is compared with the anchor chunk run just before
it, a second or so earlier, so machine load that drifts over seconds cancels. Printed per env: the
median, quartiles and minimum of these chunk-pair ratios, and the ratio of the total step rates.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys

import numpy as np

from benchmarks.anchor.anchor_env import REPO_ROOT, anchor_python, run_side, start_side, worker_command

ANCHOR_WORKER = "benchmarks.anchor._speed"
OUR_WORKER = "benchmarks.twin._speed"
CHUNK_WORKER = "benchmarks.anchor._chunk_worker"
IDS = ["ZArmReach-v0", "ZArmPush-v0", "ZArmPickAndPlace-v0"]
ANCHOR_ID = "FetchPush-v4"


class ChunkWorker:
    """A `benchmarks.anchor._chunk_worker` process of one side: `time(env_id, steps)` runs a chunk and returns
    its seconds."""

    def __init__(self, python: str, side: str) -> None:
        self.process = subprocess.Popen(worker_command(python, CHUNK_WORKER, "--side", side), stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, text=True, bufsize=1, cwd=REPO_ROOT)

    def time(self, env_id: str, steps: int) -> float:
        """Seconds of the next `steps` random steps of `env_id` in this worker."""
        self.process.stdin.write(f"{env_id} {steps}\n")
        self.process.stdin.flush()
        line = self.process.stdout.readline()
        if not line.startswith("TIME "):
            raise RuntimeError(f"chunk worker failed on {env_id}: {line!r} (exit code {self.process.poll()})")
        return float(line.split()[1])

    def close(self) -> None:
        """End the worker (it exits at the end of its input)."""
        self.process.stdin.close()
        self.process.wait()


def interleaved(chunk: int, cycles: int) -> None:
    """Alternate anchor and Z-Arm chunks; print the chunk-pair ratios per env."""
    anchor, ours = ChunkWorker(anchor_python(), "anchor"), ChunkWorker(sys.executable, "ours")
    try:
        anchor.time(ANCHOR_ID, 200)  # warm-up: make the envs, fill the caches
        for env_id in IDS:
            ours.time(env_id, 200)
        pairs: dict[str, list[tuple[float, float]]] = {env_id: [] for env_id in IDS}
        for cycle in range(cycles):
            for env_id in IDS:
                pairs[env_id].append((anchor.time(ANCHOR_ID, chunk), ours.time(env_id, chunk)))
            print(f"cycle {cycle + 1}: " + ", ".join(
                f"{i} {pairs[i][-1][0] / pairs[i][-1][1]:.2f}x" for i in IDS), flush=True)
    finally:
        anchor.close()
        ours.close()
    print(f"\n{cycles} cycles; each Z-Arm chunk of {chunk} random steps (resets included) against the anchor "
          f"{ANCHOR_ID} chunk run just before it (mujoco 3.11, its own venv)\n")
    print("| env | chunk-pair ratio: median (quartiles) | min | ratio of totals | steps/s ours (anchor) |")
    print("|---|---|---|---|---|")
    for env_id in IDS:
        anchor_s = np.array([a for a, _ in pairs[env_id]])
        ours_s = np.array([o for _, o in pairs[env_id]])
        ratios = anchor_s / ours_s
        q1, median, q3 = np.percentile(ratios, [25, 50, 75])
        rate, anchor_rate = chunk * len(ours_s) / ours_s.sum(), chunk * len(anchor_s) / anchor_s.sum()
        print(f"| {env_id} | **{median:.2f}x** ({q1:.2f}-{q3:.2f}) | {ratios.min():.2f}x "
              f"| {anchor_s.sum() / ours_s.sum():.2f}x | {rate:.0f} ({anchor_rate:.0f}) |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--concurrent", action="store_true", help="anchor and ours at the same time, per env")
    parser.add_argument("--interleaved", action="store_true", help="alternate anchor and ours chunk by chunk")
    parser.add_argument("--chunk", type=int, default=500, help="steps per chunk (--interleaved)")
    parser.add_argument("--cycles", type=int, default=20, help="anchor/ours chunk pairs per env (--interleaved)")
    args = parser.parse_args()
    if args.interleaved:
        interleaved(args.chunk, args.cycles)
        return
    common = ("--steps", str(args.steps), "--repeats", str(args.repeats))
    anchor_args = (ANCHOR_WORKER, anchor_python(), "anchor", *common, "--tasks", "push")
    rounds = []
    for _ in range(args.rounds):
        if args.concurrent:
            anchor, ours = {}, {}
            for env_id in IDS:
                wait_anchor = start_side(*anchor_args)
                ours.update(run_side(OUR_WORKER, sys.executable, "ours", *common, "--ids", env_id))
                anchor[env_id] = wait_anchor()["push"]["steps_per_s"]
        else:
            push = run_side(*anchor_args)["push"]["steps_per_s"]
            ours = run_side(OUR_WORKER, sys.executable, "ours", *common)
            anchor = dict.fromkeys(ours, push)
        rounds.append((anchor, ours))
        print(f"round {len(rounds)}: "
              + ", ".join(f"{i} {r['steps_per_s']:.0f} vs anchor FetchPush-v4 {anchor[i]:.0f} steps/s "
                          f"({r['steps_per_s'] / anchor[i]:.2f}x)" for i, r in ours.items()), flush=True)
    ids = list(rounds[0][1])
    ratios = {i: [ours[i]["steps_per_s"] / anchor[i] for anchor, ours in rounds] for i in ids}
    mode = "run at the same time" if args.concurrent else "one after the other"
    print(f"\n{args.rounds} rounds x {args.repeats} x {args.steps} random steps per env, resets included; "
          f"ratio = ours / anchor FetchPush-v4 (mujoco 3.11) within a round, the two sides {mode}\n")
    print("| env | ratio median (min-max over rounds) | steps/s (anchor) | IK us/step | IK share | physics share "
          "| IK iterations median / p99 | IK residual mm median / p99 | one IK iteration: mink.solve_ik / ours [us] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for env_id in ids:
        median = statistics.median(ratios[env_id])
        anchor, ours = min(rounds, key=lambda r: abs(r[1][env_id]["steps_per_s"] / r[0][env_id] - median))
        r = ours[env_id]
        print(f"| {env_id} | **{median:.2f}x** ({min(ratios[env_id]):.2f}-{max(ratios[env_id]):.2f}) "
              f"| {r['steps_per_s']:.0f} ({anchor[env_id]:.0f}) | {r['ik_us_per_step']:.0f} | {100 * r['ik_share']:.0f} % "
              f"| {100 * r['physics_share']:.0f} % | {r['ik_iterations_median']:.0f} / {r['ik_iterations_p99']:.0f} "
              f"| {r['ik_residual_mm_median']:.2f} / {r['ik_residual_mm_p99']:.2f} "
              f"| {r['mink_solve_ik_us']:.0f} / {r['ours_us']:.0f} |")


if __name__ == "__main__":
    main()
