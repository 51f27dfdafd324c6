"""How far does every committed learning curve get by epoch N? One row per run in the curve CSVs.

The Push targets ask for MA5 >= 0.9 by epoch 50. This reads the given curve CSVs (default: every
trainer_curves_*.csv under docs/studies/) and prints, for each run of the env (default FetchPush, ours and the
anchor's v4), the best 5-epoch moving average of the test success by epoch N, the first epoch at which that
average reaches 0.5, and the epoch from which it stays >= 0.9 (the declared criterion of
`benchmarks.trainer.curves`), then the largest best-by-N over all runs. Reads CSVs only.

    python -m benchmarks.trainer.flat_start                       # FetchPush, by epoch 50
    python -m benchmarks.trainer.flat_start --env FetchPickAndPlace --by 80
    python -m benchmarks.trainer.flat_start out/curves/curves.csv docs/studies/push/trainer_curves_*.csv
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

from zarm_envs.trainer.convergence import epoch_reached_and_held, first_at_least, moving_average

STUDIES = Path(__file__).resolve().parents[2] / "docs" / "studies"
"""Where the committed curve CSVs live (in any subfolder)."""
SMOOTH = 5


def committed_curves() -> list[Path]:
    """Every trainer_curves_*.csv under docs/studies/, sorted by file name."""
    return sorted(STUDIES.glob("**/trainer_curves_*.csv"), key=lambda path: path.name)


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
    parser.add_argument("csvs", nargs="*", type=Path, help="curve CSVs (default: docs/studies/**/trainer_curves_*.csv)")
    args = parser.parse_args()
    paths = args.csvs or committed_curves()
    print(f"| file (trainer_curves_* prefix dropped) | algo | replay | seed | epochs | best MA{SMOOTH} by "
          f"{args.by} | first MA{SMOOTH} >= 0.5 | MA{SMOOTH} >= 0.9 from |")
    print("|---|---|---|---|---|---|---|---|")
    best_overall, n_runs = 0.0, 0
    for path in paths:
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
