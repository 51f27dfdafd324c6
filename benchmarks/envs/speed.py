"""Speed against the anchor: steps/s of our Fetch-equivalent envs and of Fetch v4, in one run.

    python -m benchmarks.envs.speed [--steps 5000] [--repeats 3] [--tasks reach push slide pick_and_place]

Each side runs in its own process, one after the other on the same machine: gym.make wrappers,
seeded random actions, resets included, median of the repeats. Prints the ratio and the share of
our step time spent inside mj_step (the rest is Python overhead).
"""

from __future__ import annotations

import argparse
import sys

from benchmarks.anchor.anchor_env import TASKS, anchor_python, run_side

WORKER = "benchmarks.anchor._speed"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=TASKS)
    args = parser.parse_args()
    side_args = ("--steps", str(args.steps), "--repeats", str(args.repeats), "--tasks", *args.tasks)
    anchor = run_side(WORKER, anchor_python(), "anchor", *side_args)
    ours = run_side(WORKER, sys.executable, "ours", *side_args)
    print(f"{args.repeats} x {args.steps} random steps per env, resets included, median\n")
    print("| task | anchor Fetch v4 (mujoco 3.11) steps/s | ours steps/s | ratio | our time in mj_step |")
    print("|---|---|---|---|---|")
    for task, a in anchor.items():
        b = ours[task]
        print(f"| {task} | {a['steps_per_s']:.0f} | {b['steps_per_s']:.0f} | {b['steps_per_s'] / a['steps_per_s']:.2f}x "
              f"| {100 * b['physics_share']:.0f} % |")


if __name__ == "__main__":
    main()
