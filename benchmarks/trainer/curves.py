r"""Learning curves, uniform HER vs PHER (rank), and epochs to convergence under a declared criterion.

Runs every (env, algo, replay, seed) job round-robin one epoch at a time (each job resumes from its own
checkpoint), so a run cut short by --time-budget-s leaves every job at the same epoch (within one) and the
comparison is matched at any stopping point. One process, one torch thread: it never uses more than one core.
Each job is the run planned for --epochs (its IS exponent beta anneals from 0.4 to 1 over all of them, as in
one uninterrupted `zarm-train --epochs N`); a call trains one epoch of it and returns (`stop_after_epochs`).
Rerunning with a larger --epochs extends every job and re-plans beta over the new total. Versions before
2026-12-13 planned each call for the current epoch only, so beta was about 1 from the third epoch on.

Convergence criterion (declared before running): for each (env, algo, replay), take the mean test success
over seeds per epoch (each epoch's test success is over --test-episodes deterministic episodes, 20 by
default), smooth it with a trailing 5-epoch moving average, and report the first epoch at which the
smoothed curve is >= 0.9 (and >= 0.95) and stays there for every later epoch measured. The raw first
crossing (unsmoothed seed mean) is reported too. A run that stopped before that is "not reached by epoch N".

    python -m benchmarks.trainer.curves --envs zarm_envs/FetchPush-v0 --algos ddpg td3 --seeds 0 1 --epochs 100
    python -m benchmarks.trainer.curves --envs zarm_envs/FetchPickAndPlace-v0 --algos td3 --seeds 0 1 --epochs 150
    python -m benchmarks.trainer.curves --envs zarm_envs/FetchPush-v0 --algos ddpg --seeds 0 --epochs 150 \
        --set target_update=update polyak=0.99 lr_critic=0.002 buffer_size=204000 --out out/drlib_recipe
    python -m benchmarks.trainer.curves --envs zarm_envs/FetchPickAndPlace-v0 --algos td3 --seeds 0 --epochs 250 \
        --preset drlib --out out/pnp_drlib      # DRLib's HER-TD3 settings (zarm-train --preset drlib)
    python -m benchmarks.trainer.curves --summarize out/curves      # table + curves.png from the CSV only
    python -m benchmarks.trainer.curves --summarize a.csv b/ --max-epoch 50 --plot ab.png   # merged runs
    python -m benchmarks.trainer.curves --summarize old.csv "beta annealed=new/" --only-replays pher-rank
    python -m benchmarks.trainer.curves --summarize out/curves --per-seed   # and one line per seed
    python -m benchmarks.trainer.curves --summarize out/curves --compare her pher-rank   # per-seed test
"""

from __future__ import annotations

import argparse
import ast
import csv
import os
import signal
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

from zarm_envs.atomic_write import atomic_path, write_text_atomic  # noqa: E402
from zarm_envs.trainer.curve_files import plot_curves, read_rows, tagged_rows  # noqa: E402
from zarm_envs.trainer.curve_statistics import (  # noqa: E402
    CurveComparisonError,
    compare_replays,
    summarize,
    summarize_seeds,
)


def print_table(lines: list[dict]) -> None:
    """The lines as a Markdown table, the first line's keys as the header."""
    if not lines:
        print("no rows")
        return
    keys = list(lines[0])
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for line in lines:
        print("| " + " | ".join(str(line[k]) for k in keys) + " |")


FIELDS = ["env", "algo", "replay", "seed", "epoch", "test_success", "train_success", "env_steps", "updates",
          "wall_s", "epoch_s", "beta"]


def job_folder(env: str, algo: str, replay: str, seed: int) -> str:
    """The run folder name of one job inside --out."""
    safe = "".join(c if c.isalnum() else "_" for c in env)
    return f"{safe}_{algo}_{replay}_s{seed}"


def job_rows(run_dir: Path) -> list[dict]:
    """The epoch rows of one run (its progress.csv; [] before its first epoch)."""
    path = run_dir / "progress.csv"
    if not path.exists():
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def write_curves(out: Path, jobs: list[tuple]) -> None:
    """Rebuild OUT/curves.csv from every job's own progress.csv (atomically): one row per job and epoch."""
    with atomic_path(out / "curves.csv") as tmp, open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        for env, algo, replay, seed in jobs:
            for row in job_rows(out / job_folder(env, algo, replay, seed)):
                writer.writerow({"env": env, "algo": algo, "replay": replay, "seed": seed,
                                 **{k: row.get(k, "") for k in FIELDS[4:]}})


def claim_folder(out: Path) -> None:
    """Refuse a --out that another live driver is writing (curves.csv is rebuilt from this driver's jobs)."""
    lock = out / "driver.pid"
    if lock.exists():
        try:
            other = int(lock.read_text().strip())
            os.kill(other, 0)
        except (ValueError, ProcessLookupError, PermissionError):
            pass  # stale lock
        else:
            if other != os.getpid():
                sys.exit(f"{out} is in use by driver process {other}; give each driver its own --out")
    write_text_atomic(lock, str(os.getpid()))


class SigintBetweenEpochs:
    """The driver's own SIGINT handler, active between two jobs' epochs: it only records the request.

    ``train`` installs its own handler for the length of an epoch and restores this one afterwards. Without
    it, a driver started in the background (``nohup ... &``, where SIGINT starts out ignored) dropped a
    ``kill -INT`` that arrived between epochs.
    """

    def __init__(self) -> None:
        self.requested = False

    def _handle(self, signum: int, frame: object) -> None:
        self.requested = True
        print("\nCtrl-C: stopping before the next epoch", flush=True)

    def install(self) -> SigintBetweenEpochs:
        signal.signal(signal.SIGINT, self._handle)
        return self


def config_overrides(items: list[str]) -> dict:
    """`FIELD=VALUE` strings as TrainConfig keyword arguments, each value parsed as its field's type."""
    import dataclasses

    from zarm_envs.trainer import TrainConfig

    defaults = TrainConfig()
    fields = {f.name for f in dataclasses.fields(TrainConfig)}
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or name not in fields or name in ("env", "algo", "replay", "seed", "epochs", "run_dir"):
            sys.exit(f"--set {item!r}: expected FIELD=VALUE with FIELD a TrainConfig field other than the job's own "
                     f"(env, algo, replay, seed, epochs, run_dir)")
        kind = type(getattr(defaults, name))
        if kind is dict:  # env_kwargs="{'real_time': True}"
            parsed = ast.literal_eval(value)
            if not isinstance(parsed, dict):
                sys.exit(f"--set {item!r}: {name} takes a dict literal, e.g. {name}=\"{{'real_time': True}}\"")
            out[name] = parsed
            continue
        out[name] = tuple(int(v) for v in value.split(",")) if kind is tuple else (
            value.lower() in ("1", "true", "yes") if kind is bool else kind(value))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", nargs="+", default=["zarm_envs/FetchPush-v0"])
    parser.add_argument("--algos", nargs="+", default=["ddpg", "td3"])
    parser.add_argument("--replays", nargs="+", default=["her", "pher-rank"])
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1])
    parser.add_argument("--epochs", type=int, default=100)
    parser.add_argument("--test-episodes", type=int, default=20)
    parser.add_argument("--time-budget-s", type=float, default=float("inf"), help="stop starting epochs after this")
    parser.add_argument("--out", default="out/curves", help="folder of the jobs' runs and curves.csv/png")
    parser.add_argument("--set", nargs="+", default=[], metavar="FIELD=VALUE",
                        help="TrainConfig overrides for every new job, e.g. --set target_update=update polyak=0.99")
    parser.add_argument("--preset", metavar="NAME", default=None,
                        help="start every new job from this zarm-train preset (e.g. drlib); --set values win")
    parser.add_argument("--summarize", metavar="OUT", nargs="+", default=None,
                        help="only print the table for OUT/curves.csv (and write OUT/curves.png); several OUTs "
                             "(folders or CSV files) are merged, plotted only with --plot. TAG=OUT shows the "
                             "prioritized replays of OUT as 'pher-rank [TAG]' (her rows keep their name: beta and "
                             "the priorities do not touch uniform HER; see --tag-her)")
    parser.add_argument("--tag-her", action="store_true",
                        help="with --summarize: TAG=OUT renames uniform 'her' rows too, e.g. to compare HER "
                             "variants: --tag-her --compare her 'her [glorot]'")
    parser.add_argument("--only-replays", nargs="+", default=None, help="with --summarize: keep only these replays")
    parser.add_argument("--max-epoch", type=int, default=None, help="with --summarize: ignore later epochs")
    parser.add_argument("--merge-envs", metavar="NAME", default=None,
                        help="with --summarize: rename every env to NAME, so that --compare can pair tagged runs "
                             "made on different envs (e.g. ours against the anchor's)")
    parser.add_argument("--plot", default=None, help="with --summarize: where to write the PNG")
    parser.add_argument("--compare", nargs=2, metavar=("BASELINE", "TREATED"), default=None,
                        help="with --summarize: per-seed epochs to MA5 >= 0.9 that stays, and an exact permutation "
                             "log-rank test that TREATED converges earlier than BASELINE (e.g. --compare her pher-rank); "
                             "with several (env, algo) strata also a stratified test over all of them (the z summed, "
                             "seeds permuted within each stratum)")
    parser.add_argument("--per-seed", action="store_true",
                        help="with --summarize: also print one line per seed (its own MA5 crossings, best MA5, "
                             "mean of its last 10 epochs)")
    args = parser.parse_args()
    if args.summarize:
        rows = [r for out in args.summarize for r in tagged_rows(out, args.tag_her)]
        if args.only_replays is not None:
            rows = [r for r in rows if r["replay"].split(" [")[0] in args.only_replays]
        if args.max_epoch is not None:
            rows = [r for r in rows if int(r["epoch"]) <= args.max_epoch]
        if args.merge_envs is not None:
            for r in rows:
                r["env"] = args.merge_envs
        print_table(summarize(rows))
        if args.per_seed:
            print()
            print_table(summarize_seeds(rows))
        if args.compare:
            print()
            try:
                print_table(compare_replays(rows, *args.compare))
            except CurveComparisonError as exc:
                sys.exit(f"--compare: {exc}")
        only = Path(args.summarize[0].split("=")[-1])
        if args.plot or (len(args.summarize) == 1 and only.suffix != ".csv"):
            plot_curves(rows, Path(args.plot) if args.plot else only / "curves.png")
        return

    from zarm_envs.trainer import TrainConfig
    from zarm_envs.trainer.config import preset_values
    from zarm_envs.trainer.errors import ConfigError
    from zarm_envs.trainer.loop import train
    from zarm_envs.trainer.run_state import config_for_resume

    try:
        overrides = (preset_values(args.preset) if args.preset else {}) | config_overrides(args.set)
    except ConfigError as exc:
        sys.exit(f"--preset: {exc}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    claim_folder(out)
    jobs = [(env, algo, replay, seed) for env in args.envs for algo in args.algos for seed in args.seeds
            for replay in args.replays]
    start = time.perf_counter()
    between_epochs = SigintBetweenEpochs().install()
    for epoch in range(1, args.epochs + 1):
        for env, algo, replay, seed in jobs:
            run_dir = out / job_folder(env, algo, replay, seed)
            if len(job_rows(run_dir)) >= epoch:
                continue
            if between_epochs.requested:
                print(f"Ctrl-C between epochs: stopped before epoch {epoch} of {env} {algo} {replay} seed {seed}; "
                      "rerun the same command to resume", flush=True)
                write_curves(out, jobs)
                return
            if time.perf_counter() - start > args.time_budget_s:
                print(f"time budget reached before epoch {epoch} of {env} {algo} {replay} seed {seed}", flush=True)
                write_curves(out, jobs)
                print_table(summarize(read_rows(out)))
                plot_curves(read_rows(out), out / "curves.png")
                return
            # Every call trains the run planned for --epochs (so beta anneals over all of them, as in one
            # uninterrupted zarm-train run) and returns after one epoch.
            if (run_dir / "checkpoint.pt").exists():
                cfg, payload = config_for_resume(run_dir, {"epochs": args.epochs, "progress_bar": False})
            else:
                cfg = TrainConfig(env=env, algo=algo, replay=replay, seed=seed, epochs=args.epochs,
                                  n_test_episodes=args.test_episodes, run_dir=str(run_dir), progress_bar=False,
                                  tensorboard=False, **overrides).validate()
                payload = None
            result = train(cfg, resume_payload=payload, stop_after_epochs=1)
            write_curves(out, jobs)
            sys.stdout.flush()
            if result.stopped_by_user:
                print("Ctrl-C: stopped; rerun the same command to resume", flush=True)
                return
    write_curves(out, jobs)
    print_table(summarize(read_rows(out)))
    plot_curves(read_rows(out), out / "curves.png")


if __name__ == "__main__":
    main()
