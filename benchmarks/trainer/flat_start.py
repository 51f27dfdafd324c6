"""How far does every committed learning curve get by epoch N? One row per run in benchmarks/results.

The Push targets ask for MA5 >= 0.9 by epoch 50. This reads every committed curve CSV of the env (default
FetchPush, ours and the anchor's v4) and prints, per run, the best 5-epoch moving average of the test success
by epoch N, the first epoch at which that average reaches 0.5, and the epoch from which it stays >= 0.9 (the
declared criterion of `trainer_curves.py`), then the largest best-by-N over all runs. Reads CSVs only.

    python benchmarks/flat_start.py                       # FetchPush, by epoch 50
    python benchmarks/flat_start.py --env FetchPickAndPlace --by 80
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

from zarm_envs.trainer.convergence import epoch_reached_and_held, first_at_least, moving_average

RESULTS = Path(__file__).resolve().parent / "results"
SMOOTH = 5


def curves_of(path: Path, env: str) -> dict[tuple[str, str, str], list[float]]:
    """(algo, replay, seed) -> test success by epoch, for the runs in one CSV whose env id contains `env`."""
    by_run: dict[tuple[str, str, str], dict[int, float]] = defaultdict(dict)
    with open(path) as f:
        for row in csv.DictReader(f):
            if env.lower() in row["env"].lower():
                by_run[(row["algo"], row["replay"], row["seed"])][int(row["epoch"])] = float(row["test_success"])
    return {run: [epochs[e] for e in sorted(epochs)] for run, epochs in sorted(by_run.items())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="FetchPush", help="substring of the env id (case-insensitive)")
    parser.add_argument("--by", type=int, default=50, help="epoch N of the best-by-N column")
    args = parser.parse_args()
    print(f"| file (benchmarks/results/trainer_curves_*) | algo | replay | seed | epochs | best MA{SMOOTH} by "
          f"{args.by} | first MA{SMOOTH} >= 0.5 | MA{SMOOTH} >= 0.9 from |")
    print("|---|---|---|---|---|---|---|---|")
    best_overall, n_runs = 0.0, 0
    for path in sorted(RESULTS.glob("trainer_curves_*.csv")):
        for (algo, replay, seed), curve in curves_of(path, args.env).items():
            if not curve:
                continue
            smoothed = moving_average(curve, SMOOTH)
            best = max(smoothed[:args.by])
            half = first_at_least(smoothed, 0.5)
            held = epoch_reached_and_held(curve, 0.9, SMOOTH)
            name = path.stem.removeprefix("trainer_curves_")
            print(f"| {name} | {algo} | {replay} | {seed} | {len(curve)} | {best:.2f} | {half or '-'} | "
                  f"{held or f'not by {len(curve)}'} |")
            best_overall, n_runs = max(best_overall, best), n_runs + 1
    print(f"\n{n_runs} runs of env ids containing {args.env!r}; the largest best MA{SMOOTH} by epoch {args.by}: "
          f"{best_overall:.2f}")


if __name__ == "__main__":
    main()
