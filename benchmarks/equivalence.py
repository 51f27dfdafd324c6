"""Equivalence with the anchor: scripted success and reset statistics on the same seeds, side by side.

    python benchmarks/equivalence.py [--episodes 100] [--resets 1000]

Creates benchmarks/.anchor-venv (mujoco 3.11.0 + gymnasium-robotics 1.4.2) on first use.
Fails (exit 1) if scripted success rates differ by more than 10 points on any task.
"""

from __future__ import annotations

import argparse
import sys

from anchor_env import anchor_python, run_side


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--resets", type=int, default=1000)
    args = parser.parse_args()
    anchor = run_side("_rollouts.py", anchor_python(), "anchor", "--episodes", str(args.episodes), "--resets", str(args.resets))
    ours = run_side("_rollouts.py", sys.executable, "ours", "--episodes", str(args.episodes), "--resets", str(args.resets))
    ok = True
    print(f"seeds 0..{args.episodes - 1} for scripted episodes, 0..{args.resets - 1} for resets\n")
    print("| task | quantity | anchor (Fetch v4) | ours | difference |\n|---|---|---|---|---|")
    for task, values in anchor.items():
        for key, a in values.items():
            b = ours[task][key]
            print(f"| {task} | {key} | {a:.4f} | {b:.4f} | {b - a:+.4f} |")
        gap = abs(ours[task]["scripted success"] - values["scripted success"])
        ok &= gap <= 0.10
    print("\nscripted success within 10 points on every task:", "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
