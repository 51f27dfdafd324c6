"""Statistics over learning curves of several runs: epochs to convergence, per seed and per group, and an exact
permutation log-rank test that one replay converges earlier than another.

A row is one epoch of one run, as in the learning-curve benchmark's curves.csv: the keys "env", "algo",
"replay", "seed", "epoch" (1-based) and "test_success" (strings or numbers). The criterion is the declared one of
`zarm_envs.trainer.convergence`: the trailing SMOOTH-epoch moving average reaches a threshold and holds. The
log-rank test needs scipy.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from itertools import combinations

import numpy as np

from zarm_envs.trainer.convergence import epoch_reached_and_held, first_at_least, moving_average
from zarm_envs.trainer.errors import TrainerError

THRESHOLDS = (0.9, 0.95)
"""The test-success levels the summary reports epochs to."""
SMOOTH = 5
"""Window of the trailing moving average [epochs]."""
MAX_STRATIFIED_SPLITS = 5_000_000
"""Most within-stratum permutations `stratified_permutation` enumerates."""

Row = dict[str, str]
SeedTime = tuple[int, bool]
"""(epoch, converged): converged, the seed's MA5 is >= 0.9 from that epoch on; else its last epoch (censored)."""
Splits = tuple[float, list[float]]
"""A log-rank statistic and the statistics of every split of the pooled seeds (`logrank_splits`)."""


class CurveComparisonError(TrainerError, ValueError):
    """A comparison of replays cannot be made from the given rows."""


def _first_or_dash(curve: Sequence[float], threshold: float) -> int | str:
    first = first_at_least(curve, threshold)
    return "-" if first is None else first


def _curves(rows: list[Row]) -> dict[tuple[str, str, str], dict[int, dict[int, float]]]:
    """(env, algo, replay) -> seed -> epoch -> test success."""
    curves: dict[tuple[str, str, str], dict[int, dict[int, float]]] = defaultdict(lambda: defaultdict(dict))
    for r in rows:
        curves[(r["env"], r["algo"], r["replay"])][int(r["seed"])][int(r["epoch"])] = float(r["test_success"])
    return curves


def summarize(rows: list[Row]) -> list[dict]:
    """One line per (env, algo, replay): seeds, epochs measured, and the epochs at which the seed-mean curve
    reaches each of THRESHOLDS (smoothed and holding, and raw first crossing; ">N" if not by epoch N)."""
    out = []
    for (env, algo, replay), by_seed in sorted(_curves(rows).items()):
        n_epochs = min(len(v) for v in by_seed.values())
        mean = [sum(by_seed[s][e] for s in by_seed) / len(by_seed) for e in range(1, n_epochs + 1)]
        line = {"env": env, "algo": algo, "replay": replay, "seeds": len(by_seed), "epochs_measured": n_epochs,
                "final_mean_success": round(mean[-1], 3) if mean else float("nan"),
                "best_smoothed": round(max(moving_average(mean, SMOOTH)), 3) if mean else float("nan")}
        for th in THRESHOLDS:
            smoothed = epoch_reached_and_held(mean, th, SMOOTH)
            raw = first_at_least(mean, th)
            line[f"epochs_to_{th}_ma{SMOOTH}_stays"] = smoothed if smoothed is not None else f">{n_epochs}"
            line[f"first_raw_{th}"] = raw if raw is not None else f">{n_epochs}"
        out.append(line)
    return out


def summarize_seeds(rows: list[Row], last: int = 10) -> list[dict]:
    """One line per (env, algo, replay, seed): when its own MA5 first reaches 0.5 and 0.9, when it reaches
    0.9 and stays, its best MA5, and its mean test success over its last `last` epochs."""
    out = []
    for (env, algo, replay), by_seed in sorted(_curves(rows).items()):
        for seed, by_epoch in sorted(by_seed.items()):
            curve = [by_epoch[e] for e in sorted(by_epoch)]
            smoothed = moving_average(curve, SMOOTH)
            n = len(curve)
            stays = epoch_reached_and_held(curve, 0.9, SMOOTH)
            tail = curve[-last:]
            out.append({"env": env, "algo": algo, "replay": replay, "seed": seed, "epochs": n,
                        f"first_ma{SMOOTH}_0.5": _first_or_dash(smoothed, 0.5),
                        f"first_ma{SMOOTH}_0.9": _first_or_dash(smoothed, 0.9),
                        f"ma{SMOOTH}_0.9_stays": stays if stays is not None else "-",
                        "first_raw_0.9": _first_or_dash(curve, 0.9),
                        f"best_ma{SMOOTH}": round(max(smoothed), 3) if smoothed else float("nan"),
                        f"last_{last}_epochs": f"{n - len(tail) + 1}-{n}",
                        f"mean_last_{last}": round(sum(tail) / len(tail), 3) if tail else float("nan")})
    return out


def seed_convergence(rows: list[Row]) -> dict[tuple[str, str, str], dict[int, SeedTime]]:
    """Per (env, algo, replay) and seed: (epoch, converged), see `SeedTime`."""
    out: dict[tuple[str, str, str], dict[int, SeedTime]] = {}
    for key, by_seed in _curves(rows).items():
        out[key] = {}
        for seed, by_epoch in by_seed.items():
            stays = epoch_reached_and_held([by_epoch[e] for e in sorted(by_epoch)], 0.9, SMOOTH)
            out[key][seed] = (stays, True) if stays is not None else (len(by_epoch), False)
    return out


def logrank_splits(treated: list[SeedTime], baseline: list[SeedTime]) -> Splits:
    """Log-rank statistic of `treated` against `baseline` (positive: treated converges earlier), and the same
    statistic for every way to split the pooled seeds into groups of these sizes (the permutation
    distribution). Empty when no seed converged: then the test has nothing to rank."""
    from scipy.stats import CensoredData, logrank

    pooled = treated + baseline

    def data(idx: Sequence[int]) -> CensoredData:
        return CensoredData(uncensored=[pooled[i][0] for i in idx if pooled[i][1]],
                            right=[pooled[i][0] for i in idx if not pooled[i][1]])

    def statistic(group: tuple[int, ...]) -> float:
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


def logrank_permutation(treated: list[SeedTime], baseline: list[SeedTime]) -> tuple[float, float]:
    """Log-rank statistic of `treated` against `baseline` (positive: treated converges earlier) and its exact
    one-sided permutation p-value (`logrank_splits`, `permutation_p`)."""
    observed, splits = logrank_splits(treated, baseline)
    return observed, permutation_p(observed, splits)


def stratified_permutation(strata: list[Splits]) -> tuple[float, float]:
    """Exact one-sided p-value over several strata (e.g. Push DDPG, Push TD3, PickAndPlace TD3): the statistic
    is the sum of the strata's log-rank z, and the seeds are permuted within each stratum only, never across.
    `strata` holds each stratum's (observed, splits) from `logrank_splits`; strata without splits are skipped.

    Raises:
        CurveComparisonError: More than MAX_STRATIFIED_SPLITS permutations.
    """
    strata = [(obs, splits) for obs, splits in strata if splits]
    if not strata:
        return float("nan"), 1.0
    total = int(np.prod([len(splits) for _, splits in strata], dtype=np.float64))
    if total > MAX_STRATIFIED_SPLITS:
        raise CurveComparisonError(f"{total} within-stratum permutations over {len(strata)} strata is more than "
                                   f"{MAX_STRATIFIED_SPLITS}; compare fewer strata at a time")
    sums = np.zeros(1)
    for _, splits in strata:
        sums = (sums[:, None] + np.asarray(splits)[None, :]).ravel()
    observed = sum(obs for obs, _ in strata)
    return observed, float(np.mean(sums >= observed - 1e-9))


def _times(group: dict[int, SeedTime]) -> str:
    return " ".join(f"s{s}:{t}" if c else f"s{s}:>{t}" for s, (t, c) in sorted(group.items()))


def _converged(seeds: list[SeedTime]) -> str:
    return f"{sum(c for _, c in seeds)}/{len(seeds)}"


def compare_replays(rows: list[Row], baseline: str, treated: str) -> list[dict]:
    """Per (env, algo): each seed's epochs to MA5 >= 0.9 that stays for both replays (">N": not by its last
    epoch N), how many converged, and the exact permutation log-rank p-value that `treated` converges earlier.
    With two or more (env, algo) strata, a last line pools them (`stratified_permutation`).

    Raises:
        CurveComparisonError: No rows have replay `baseline` or `treated` (the message lists those present).
    """
    conv = seed_convergence(rows)
    replays = sorted({replay for _, _, replay in conv})
    for name in (baseline, treated):
        if name not in replays:
            raise CurveComparisonError(f"no rows have replay {name!r}; the inputs have {replays} "
                                       "(a TAG=OUT input renames its prioritized replays to 'NAME [TAG]')")
    out, strata, pairs = [], [], []
    for env, algo in sorted({(e, a) for e, a, _ in conv}):
        a, b = conv.get((env, algo, treated)), conv.get((env, algo, baseline))
        if not a or not b:
            continue
        stat, splits = logrank_splits([a[s] for s in sorted(a)], [b[s] for s in sorted(b)])
        strata.append((stat, splits))
        pairs.append((a, b))
        out.append({"env": env, "algo": algo, f"{treated} epochs to MA5 0.9 stays": _times(a),
                    f"{baseline} epochs to MA5 0.9 stays": _times(b),
                    "converged": f"{_converged(list(a.values()))} vs {_converged(list(b.values()))}",
                    "logrank z": round(stat, 2), "exact one-sided p": round(permutation_p(stat, splits), 3)})
    if len(out) >= 2:
        stat, p = stratified_permutation(strata)
        out.append({"env": f"all {len(out)} (stratified)", "algo": "-", f"{treated} epochs to MA5 0.9 stays": "-",
                    f"{baseline} epochs to MA5 0.9 stays": "-",
                    "converged": f"{_converged([v for a, _ in pairs for v in a.values()])} vs "
                                 f"{_converged([v for _, b in pairs for v in b.values()])}",
                    "logrank z": f"{stat:.2f} (sum)", "exact one-sided p": f"{p:.2g}"})
    return out
