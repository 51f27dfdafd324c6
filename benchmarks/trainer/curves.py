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

    python benchmarks/trainer_curves.py --envs zarm_envs/FetchPush-v0 --algos ddpg td3 --seeds 0 1 --epochs 100
    python benchmarks/trainer_curves.py --envs zarm_envs/FetchPickAndPlace-v0 --algos td3 --seeds 0 1 --epochs 150
    python benchmarks/trainer_curves.py --envs zarm_envs/FetchPush-v0 --algos ddpg --seeds 0 --epochs 150 \
        --set target_update=update polyak=0.99 lr_critic=0.002 buffer_size=204000 --out out/drlib_recipe
    python benchmarks/trainer_curves.py --envs zarm_envs/FetchPickAndPlace-v0 --algos td3 --seeds 0 --epochs 250 \
        --preset drlib --out out/pnp_drlib      # DRLib's HER-TD3 settings (zarm-train --preset drlib)
    python benchmarks/trainer_curves.py --summarize out/curves      # table + curves.png from the CSV only
    python benchmarks/trainer_curves.py --summarize a.csv b/ --max-epoch 50 --plot ab.png   # merged runs
    python benchmarks/trainer_curves.py --summarize old.csv "beta annealed=new/" --only-replays pher-rank
    python benchmarks/trainer_curves.py --summarize out/curves --per-seed   # and one line per seed
    python benchmarks/trainer_curves.py --summarize out/curves --compare her pher-rank   # per-seed test
"""

from __future__ import annotations

import argparse
import ast
import csv
import os
import signal
import sys
import time
from collections import defaultdict
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # this checkout's zarm_envs, not an installed one

from zarm_envs.trainer.convergence import epoch_reached_and_held, moving_average
from zarm_envs.trainer.convergence import first_at_least as first_epoch_at_least

THRESHOLDS = (0.9, 0.95)
SMOOTH = 5


def epochs_to(curve: list[float], threshold: float, smooth: int) -> int | None:
    """First 1-based epoch whose trailing moving average is >= threshold and stays so; None if never."""
    return epoch_reached_and_held(curve, threshold, smooth)


def first_at_least(curve: list[float], threshold: float) -> int | str:
    """First 1-based epoch with a value >= threshold ("-" if none)."""
    first = first_epoch_at_least(curve, threshold)
    return "-" if first is None else first


def summarize_seeds(rows: list[dict], last: int = 10) -> list[dict]:
    """One line per (env, algo, replay, seed): when its own MA5 first reaches 0.5 and 0.9, when it reaches
    0.9 and stays, its best MA5, and its mean test success over its last `last` epochs."""
    groups: dict[tuple, dict[int, float]] = defaultdict(dict)
    for r in rows:
        groups[(r["env"], r["algo"], r["replay"], int(r["seed"]))][int(r["epoch"])] = float(r["test_success"])
    out = []
    for (env, algo, replay, seed), by_epoch in sorted(groups.items()):
        curve = [by_epoch[e] for e in sorted(by_epoch)]
        smoothed = moving_average(curve, SMOOTH)
        n = len(curve)

        stays = epochs_to(curve, 0.9, SMOOTH)
        tail = curve[-last:]
        out.append({"env": env, "algo": algo, "replay": replay, "seed": seed, "epochs": n,
                    f"first_ma{SMOOTH}_0.5": first_at_least(smoothed, 0.5), f"first_ma{SMOOTH}_0.9": first_at_least(smoothed, 0.9),
                    f"ma{SMOOTH}_0.9_stays": stays if stays is not None else "-",
                    "first_raw_0.9": first_at_least(curve, 0.9),
                    f"best_ma{SMOOTH}": round(max(smoothed), 3) if smoothed else float("nan"),
                    f"last_{last}_epochs": f"{n - len(tail) + 1}-{n}",
                    f"mean_last_{last}": round(sum(tail) / len(tail), 3) if tail else float("nan")})
    return out


def seed_convergence(rows: list[dict]) -> dict[tuple, dict[int, tuple[int, bool]]]:
    """Per (env, algo, replay) and seed: (epoch, converged). converged: the seed's own MA5 is >= 0.9 from
    that epoch on; otherwise the epoch is the seed's last one (right-censored: not converged by then)."""
    curves: dict[tuple, dict[int, dict[int, float]]] = defaultdict(lambda: defaultdict(dict))
    for r in rows:
        curves[(r["env"], r["algo"], r["replay"])][int(r["seed"])][int(r["epoch"])] = float(r["test_success"])
    out: dict[tuple, dict[int, tuple[int, bool]]] = {}
    for key, by_seed in curves.items():
        out[key] = {}
        for seed, by_epoch in by_seed.items():
            stays = epochs_to([by_epoch[e] for e in sorted(by_epoch)], 0.9, SMOOTH)
            out[key][seed] = (stays, True) if stays is not None else (len(by_epoch), False)
    return out


def logrank_splits(treated: list[tuple[int, bool]], baseline: list[tuple[int, bool]]) -> tuple[float, list[float]]:
    """Log-rank statistic of `treated` against `baseline` (positive: treated converges earlier), and the same
    statistic for every way to split the pooled seeds into groups of these sizes (the permutation
    distribution). Empty when no seed converged: then the test has nothing to rank."""
    from itertools import combinations

    from scipy.stats import CensoredData, logrank

    pooled = treated + baseline

    def statistic(group: tuple[int, ...]) -> float:
        def data(idx):
            return CensoredData(uncensored=[pooled[i][0] for i in idx if pooled[i][1]],
                                right=[pooled[i][0] for i in idx if not pooled[i][1]])
        rest = [i for i in range(len(pooled)) if i not in group]
        return float(logrank(data(group), data(rest)).statistic)

    if not any(converged for _, converged in pooled):
        return float("nan"), []
    observed = statistic(tuple(range(len(treated))))
    return observed, [statistic(group) for group in combinations(range(len(pooled)), len(treated))]


def permutation_p(observed: float, splits: list[float]) -> float:
    """Exact one-sided p-value: the share of the splits whose statistic is at least the observed one (1.0
    without splits). Exact for few seeds, where the asymptotic p-value is not."""
    return sum(s >= observed - 1e-12 for s in splits) / len(splits) if splits else 1.0


def logrank_permutation(treated: list[tuple[int, bool]], baseline: list[tuple[int, bool]]) -> tuple[float, float]:
    """Log-rank statistic of `treated` against `baseline` (positive: treated converges earlier) and its exact
    one-sided permutation p-value (`logrank_splits`, `permutation_p`)."""
    observed, splits = logrank_splits(treated, baseline)
    return observed, permutation_p(observed, splits)


MAX_STRATIFIED_SPLITS = 5_000_000


def stratified_permutation(strata: list[tuple[float, list[float]]]) -> tuple[float, float]:
    """Exact one-sided p-value over several strata (e.g. Push DDPG, Push TD3, PickAndPlace TD3): the statistic
    is the sum of the strata's log-rank z, and the seeds are permuted within each stratum only, never across.
    `strata` holds each stratum's (observed, splits) from `logrank_splits`; strata without splits are skipped."""
    import numpy as np

    strata = [(obs, splits) for obs, splits in strata if splits]
    if not strata:
        return float("nan"), 1.0
    total = int(np.prod([len(splits) for _, splits in strata], dtype=np.float64))
    if total > MAX_STRATIFIED_SPLITS:
        raise SystemExit(f"--compare: {total} within-stratum permutations over {len(strata)} strata is more than "
                         f"{MAX_STRATIFIED_SPLITS}; compare fewer strata at a time")
    sums = np.zeros(1)
    for _, splits in strata:
        sums = (sums[:, None] + np.asarray(splits)[None, :]).ravel()
    observed = sum(obs for obs, _ in strata)
    return observed, float(np.mean(sums >= observed - 1e-9))


def compare_replays(rows: list[dict], baseline: str, treated: str) -> list[dict]:
    """Per (env, algo): each seed's epochs to MA5 >= 0.9 that stays for both replays (">N": not by its last
    epoch N), how many converged, and the exact permutation log-rank p-value that `treated` converges earlier.
    With two or more (env, algo) strata, a last line pools them (`stratified_permutation`)."""
    conv = seed_convergence(rows)
    replays = sorted({replay for _, _, replay in conv})
    for name in (baseline, treated):
        if name not in replays:
            raise SystemExit(f"--compare: no rows have replay {name!r}; the inputs have {replays} "
                             "(a TAG=OUT input renames its prioritized replays to 'NAME [TAG]')")
    out, strata, pairs = [], [], []

    def converged(seeds: list[tuple[int, bool]]) -> str:
        return f"{sum(c for _, c in seeds)}/{len(seeds)}"

    for env, algo in sorted({(e, a) for e, a, _ in conv}):
        a, b = conv.get((env, algo, treated)), conv.get((env, algo, baseline))
        if not a or not b:
            continue
        stat, splits = logrank_splits([a[s] for s in sorted(a)], [b[s] for s in sorted(b)])
        p = permutation_p(stat, splits)
        strata.append((stat, splits))
        pairs.append((a, b))

        def times(group):
            return " ".join(f"s{s}:{t}" if c else f"s{s}:>{t}" for s, (t, c) in sorted(group.items()))
        out.append({"env": env, "algo": algo, f"{treated} epochs to MA5 0.9 stays": times(a),
                    f"{baseline} epochs to MA5 0.9 stays": times(b),
                    "converged": f"{converged(list(a.values()))} vs {converged(list(b.values()))}",
                    "logrank z": round(stat, 2), "exact one-sided p": round(p, 3)})
    if len(out) >= 2:
        stat, p = stratified_permutation(strata)
        out.append({"env": f"all {len(out)} (stratified)", "algo": "-", f"{treated} epochs to MA5 0.9 stays": "-",
                    f"{baseline} epochs to MA5 0.9 stays": "-",
                    "converged": f"{converged([v for a, _ in pairs for v in a.values()])} vs "
                                 f"{converged([v for _, b in pairs for v in b.values()])}",
                    "logrank z": f"{stat:.2f} (sum)", "exact one-sided p": f"{p:.2g}"})
    return out


def summarize(rows: list[dict]) -> list[dict]:
    """One line per (env, algo, replay): seeds, epochs measured, epochs to each threshold."""
    groups: dict[tuple, dict[int, dict[int, float]]] = defaultdict(lambda: defaultdict(dict))
    for r in rows:
        groups[(r["env"], r["algo"], r["replay"])][int(r["seed"])][int(r["epoch"])] = float(r["test_success"])
    out = []
    for (env, algo, replay), by_seed in sorted(groups.items()):
        n_epochs = min(len(v) for v in by_seed.values())
        mean = [sum(by_seed[s][e] for s in by_seed) / len(by_seed) for e in range(1, n_epochs + 1)]
        line = {"env": env, "algo": algo, "replay": replay, "seeds": len(by_seed), "epochs_measured": n_epochs,
                "final_mean_success": round(mean[-1], 3) if mean else float("nan"),
                "best_smoothed": round(max(moving_average(mean, SMOOTH)), 3) if mean else float("nan")}
        for th in THRESHOLDS:
            smoothed = epochs_to(mean, th, SMOOTH)
            raw = next((i + 1 for i, v in enumerate(mean) if v >= th), None)
            line[f"epochs_to_{th}_ma{SMOOTH}_stays"] = smoothed if smoothed is not None else f">{n_epochs}"
            line[f"first_raw_{th}"] = raw if raw is not None else f">{n_epochs}"
        out.append(line)
    return out


def plot(rows: list[dict], path: Path) -> None:
    """One panel per (env, algo): seed-mean test success per epoch for each replay, thin lines per seed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves: dict[tuple, dict[str, dict[int, dict[int, float]]]] = defaultdict(lambda: defaultdict(lambda: defaultdict(dict)))
    for r in rows:
        curves[(r["env"], r["algo"])][r["replay"]][int(r["seed"])][int(r["epoch"])] = float(r["test_success"])
    if not curves:
        return
    replays = sorted({replay for by_replay in curves.values() for replay in by_replay})
    legend_below = len(replays) > 3  # a long legend inside the panel would hide the curves' climb
    height = 3.6 + (0.22 * ((len(replays) + 1) // 2) + 0.3 if legend_below else 0.0)
    fig, axes = plt.subplots(1, len(curves), figsize=(5.5 * len(curves), height), dpi=110, squeeze=False)
    color = {replay: f"C{i}" for i, replay in enumerate(replays)}  # one colour per replay in every panel
    for ax, ((env, algo), by_replay) in zip(axes[0], sorted(curves.items())):
        for replay, by_seed in sorted(by_replay.items()):
            n = min(len(v) for v in by_seed.values())
            mean = [sum(by_seed[s][e] for s in by_seed) / len(by_seed) for e in range(1, n + 1)]
            line, = ax.plot(range(1, n + 1), mean, color=color[replay], label=f"{replay} ({len(by_seed)} seed{'s' if len(by_seed) != 1 else ''})")
            for seed_curve in by_seed.values():
                ax.plot(sorted(seed_curve), [seed_curve[e] for e in sorted(seed_curve)], color=line.get_color(),
                        alpha=0.25, lw=0.8)
        ax.set_title(f"{env} {algo}", fontsize=9)
        ax.set_xlabel("epoch (2,500 env steps)")
        ax.set_ylabel("test success")
        ax.set_ylim(-0.03, 1.03)
        ax.grid(alpha=0.3)
        if legend_below:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize=7, frameon=False)
        else:
            ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def print_table(lines: list[dict]) -> None:
    if not lines:
        print("no rows")
        return
    keys = list(lines[0])
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for line in lines:
        print("| " + " | ".join(str(line[k]) for k in keys) + " |")


def read_rows(out: Path) -> list[dict]:
    """The rows of OUT/curves.csv, or of OUT itself if it is a CSV file ([] if missing)."""
    path = out if out.suffix == ".csv" else out / "curves.csv"
    if not path.exists():
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def tagged_rows(spec: str, tag_her: bool = False) -> list[dict]:
    """The rows of a --summarize input `OUT` or `TAG=OUT` (prioritized replays renamed `replay [TAG]`, and
    uniform `her` too when `tag_her`, to compare variants of HER itself)."""
    tag, _, out = spec.rpartition("=")
    rows = read_rows(Path(out))
    if tag:
        for r in rows:
            if tag_her or r["replay"] != "her":
                r["replay"] = f"{r['replay']} [{tag}]"
    return rows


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
    tmp = out / "curves.csv.tmp"
    with open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        for env, algo, replay, seed in jobs:
            for row in job_rows(out / job_folder(env, algo, replay, seed)):
                writer.writerow({"env": env, "algo": algo, "replay": replay, "seed": seed,
                                 **{k: row.get(k, "") for k in FIELDS[4:]}})
    os.replace(tmp, out / "curves.csv")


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
    lock.write_text(str(os.getpid()))


class SigintBetweenEpochs:
    """The driver's own SIGINT handler, active between two jobs' epochs: it only records the request.

    ``train`` installs its own handler for the length of an epoch and restores this one afterwards. Without
    it, a driver started in the background (``nohup ... &``, where SIGINT starts out ignored) dropped a
    ``kill -INT`` that arrived between epochs.
    """

    def __init__(self) -> None:
        self.requested = False

    def _handle(self, signum, frame) -> None:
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
    parser.add_argument("--out", default="out/curves")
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
            print_table(compare_replays(rows, *args.compare))
        only = Path(args.summarize[0].split("=")[-1])
        if args.plot or (len(args.summarize) == 1 and only.suffix != ".csv"):
            plot(rows, Path(args.plot) if args.plot else only / "curves.png")
        return

    from zarm_envs.trainer import TrainConfig
    from zarm_envs.trainer.config import preset_values
    from zarm_envs.trainer.errors import ConfigError
    from zarm_envs.trainer.loop import config_for_resume, train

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
                plot(read_rows(out), out / "curves.png")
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
    plot(read_rows(out), out / "curves.png")


if __name__ == "__main__":
    main()
