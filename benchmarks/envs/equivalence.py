"""Equivalence with the anchor: scripted success, reset, random-action and grasp statistics on the same seeds.

    python -m benchmarks.envs.equivalence [--episodes 100] [--resets 1000] [--random-episodes 300] [--tasks ...]

The random-action rows replay the same seeded open-loop uniform actions on both sides: how often the cube
moves (what HER exploration starts from) and how far the grip travels. The paired line after the table
gives, per task, the median distance between the two sides' final grip positions over those episodes.
The grasp rows (PickAndPlace, `benchmarks.anchor._grasp_hold`) lift the cube with the scripted controller on
--episodes seeds and count how often it is still held after fast or random motions.

Creates benchmarks/.anchor-venv (mujoco 3.11.0 + gymnasium-robotics 1.4.2) on first use, unless ZARM_ANCHOR_VENV
names an existing one. Fails (exit 1) if scripted success rates differ by more than 10 points on any task that
has a scripted controller in `zarm_envs.scripted.POLICIES` (a task without one gets only the reset and
random-action rows).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from benchmarks.anchor.anchor_env import TASKS, anchor_python, run_side

WORKER = "benchmarks.anchor._rollouts"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--resets", type=int, default=1000)
    parser.add_argument("--random-episodes", type=int, default=300)
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=TASKS)
    args = parser.parse_args()
    side_args = ["--episodes", str(args.episodes), "--resets", str(args.resets),
                 "--random-episodes", str(args.random_episodes), "--tasks", *args.tasks]
    anchor = run_side(WORKER, anchor_python(), "anchor", *side_args)
    ours = run_side(WORKER, sys.executable, "ours", *side_args)
    ok = True
    print(f"seeds 0..{args.episodes - 1} for scripted episodes, 0..{args.resets - 1} for resets, "
          f"{args.random_episodes} random-action episodes\n")
    print("| task | quantity | anchor (Fetch v4) | ours | difference |\n|---|---|---|---|---|")
    paired = {}
    for task, values in anchor.items():
        for key, a in values.items():
            if key.startswith("_"):
                continue
            b = ours[task][key]
            print(f"| {task} | {key} | {a:.4f} | {b:.4f} | {b - a:+.4f} |")
        if "scripted success" in values:
            ok &= abs(ours[task]["scripted success"] - values["scripted success"]) <= 0.10
        distance = np.linalg.norm(np.array(values["_grip_end"]) - np.array(ours[task]["_grip_end"]), axis=1)
        paired[task] = (np.median(distance), np.percentile(distance, 90))
    print("\nfinal grip position after the same random actions, ours against the anchor (median / p90):")
    for task, (median, p90) in paired.items():
        print(f"  {task}: {1000 * median:.1f} / {1000 * p90:.1f} mm")
    print("\nscripted success within 10 points on every task with a scripted controller:", "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
