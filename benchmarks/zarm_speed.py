"""Speed of the Z-Arm envs (mink IK included) against the anchor FetchPush-v4, in one run.

    python benchmarks/zarm_speed.py [--steps 5000] [--repeats 3]

The anchor runs in its own venv (benchmarks/.anchor-venv, built on first use) right before ours, on the
same machine: seeded random actions, resets included, median of the repeats. Also prints the IK time per
step, the IK iterations per step and the IK residual (median and p99) over the random rollout.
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
    common = ("--steps", str(args.steps), "--repeats", str(args.repeats))
    anchor = run_side("_speed.py", anchor_python(), "anchor", *common)["push"]["steps_per_s"]
    ours = run_side("_zarm_speed.py", sys.executable, "ours", *common)
    print(f"{args.repeats} x {args.steps} random steps per env, resets included, median; anchor FetchPush-v4 "
          f"(mujoco 3.11): {anchor:.0f} steps/s\n")
    print("| env | steps/s | vs anchor FetchPush | IK us/step | IK share | physics share | IK iterations "
          "median / p99 | IK residual mm median / p99 |")
    print("|---|---|---|---|---|---|---|---|")
    for env_id, r in ours.items():
        print(f"| {env_id} | {r['steps_per_s']:.0f} | {r['steps_per_s'] / anchor:.2f}x | {r['ik_us_per_step']:.0f} "
              f"| {100 * r['ik_share']:.0f} % | {100 * r['physics_share']:.0f} % | {r['ik_iterations_median']:.0f} / "
              f"{r['ik_iterations_p99']:.0f} | {r['ik_residual_mm_median']:.2f} / {r['ik_residual_mm_p99']:.2f} |")


if __name__ == "__main__":
    main()
