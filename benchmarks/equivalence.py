"""Equivalence with the anchor: scripted success and reset statistics on the same seeds, side by side.

    python benchmarks/equivalence.py [--episodes 100] [--resets 1000]

Creates benchmarks/.anchor-venv (mujoco 3.11.0 + gymnasium-robotics 1.4.2) on first use.
Fails (exit 1) if scripted success rates differ by more than 10 points on any task.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

from anchor_env import anchor_python

HERE = Path(__file__).resolve().parent


def run_side(python: str, side: str, episodes: int, resets: int) -> dict:
    out = subprocess.run(
        [python, str(HERE / "_rollouts.py"), "--side", side, "--episodes", str(episodes), "--resets", str(resets)],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(next(line for line in out.splitlines() if line.startswith("RESULT "))[7:])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--resets", type=int, default=1000)
    args = parser.parse_args()
    anchor = run_side(anchor_python(), "anchor", args.episodes, args.resets)
    ours = run_side(sys.executable, "ours", args.episodes, args.resets)
    ok = True
    print(f"seeds 0..{args.episodes - 1} for scripted episodes, 0..{args.resets - 1} for resets\n")
    print(f"| task | quantity | anchor (Fetch v4) | ours | difference |\n|---|---|---|---|---|")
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
