"""Speed of the Z-Arm envs (mink IK included) against the anchor FetchPush-v4, side by side.

    python benchmarks/zarm_speed.py [--steps 3000] [--repeats 3] [--rounds 3] [--concurrent]

The anchor runs in its own venv (benchmarks/.anchor-venv, built on first use). Each round runs the anchor
FetchPush-v4 and then ours on the same machine (seeded random actions, resets included, median of the
repeats), and the ratio is taken within the round, so load that changes between rounds cancels out. With
--concurrent, each round instead runs the anchor and one Z-Arm env at the same time, one process per core
(a 2-core machine), so both see the same machine state; do not run anything else meanwhile. Printed: every
round's ratios, then the median round with the IK time per step, the IK iterations per step, the IK
residual (median and p99) over the random rollout, and the time of one IK iteration on 200 of the
rollout's states: `mink.solve_ik` against our assembly of the same QP.
"""

from __future__ import annotations

import argparse
import statistics
import sys

from anchor_env import anchor_python, run_side, start_side

IDS = ["ZArmReach-v0", "ZArmPush-v0", "ZArmPickAndPlace-v0"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--concurrent", action="store_true", help="anchor and ours at the same time, per env")
    args = parser.parse_args()
    common = ("--steps", str(args.steps), "--repeats", str(args.repeats))
    anchor_args = ("_speed.py", anchor_python(), "anchor", *common, "--tasks", "push")
    rounds = []
    for _ in range(args.rounds):
        if args.concurrent:
            anchor, ours = {}, {}
            for env_id in IDS:
                wait_anchor = start_side(*anchor_args)
                ours.update(run_side("_zarm_speed.py", sys.executable, "ours", *common, "--ids", env_id))
                anchor[env_id] = wait_anchor()["push"]["steps_per_s"]
        else:
            push = run_side(*anchor_args)["push"]["steps_per_s"]
            ours = run_side("_zarm_speed.py", sys.executable, "ours", *common)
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
