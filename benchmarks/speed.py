"""Speed against the anchor: steps/s of our Fetch-equivalent envs and of Fetch v4, in one run.

    python benchmarks/speed.py [--steps 5000] [--repeats 3]

Each side runs in its own process, one after the other on the same machine: gym.make wrappers,
seeded random actions, resets included, median of the repeats. Prints the ratio and the share of
our step time spent inside mj_step (the rest is Python overhead).
"""

from __future__ import annotations

import argparse
import sys

from anchor_env import anchor_python, run_side


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    anchor = run_side("_speed.py", anchor_python(), "anchor", "--steps", str(args.steps), "--repeats", str(args.repeats))
    ours = run_side("_speed.py", sys.executable, "ours", "--steps", str(args.steps), "--repeats", str(args.repeats))
    print(f"{args.repeats} x {args.steps} random steps per env, resets included, median\n")
    print("| task | anchor Fetch v4 (mujoco 3.11) steps/s | ours steps/s | ratio | our time in mj_step |")
    print("|---|---|---|---|---|")
    for task, a in anchor.items():
        b = ours[task]
        print(f"| {task} | {a['steps_per_s']:.0f} | {b['steps_per_s']:.0f} | {b['steps_per_s'] / a['steps_per_s']:.2f}x "
              f"| {100 * b['physics_share']:.0f} % |")


if __name__ == "__main__":
    main()
