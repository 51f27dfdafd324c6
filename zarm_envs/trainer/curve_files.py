"""Learning-curve files of several runs: read (and tag) the rows of a curves.csv, plot them to one figure.

A row is one epoch of one run (see `zarm_envs.trainer.curve_statistics`). The figure needs matplotlib.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from pathlib import Path

from zarm_envs.atomic_write import atomic_path

Row = dict[str, str]


def read_rows(out: Path) -> list[Row]:
    """The rows of OUT/curves.csv, or of OUT itself if it is a CSV file ([] if missing)."""
    path = out if out.suffix == ".csv" else out / "curves.csv"
    if not path.exists():
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def tagged_rows(spec: str, tag_her: bool = False) -> list[Row]:
    """The rows of an input `OUT` or `TAG=OUT`: with a tag, the prioritized replays are renamed `replay [TAG]`,
    and uniform `her` too when `tag_her` (to compare variants of HER itself)."""
    tag, _, out = spec.rpartition("=")
    rows = read_rows(Path(out))
    if tag:
        for r in rows:
            if tag_her or r["replay"] != "her":
                r["replay"] = f"{r['replay']} [{tag}]"
    return rows


def plot_curves(rows: list[Row], path: Path) -> None:
    """One panel per (env, algo): seed-mean test success per epoch for each replay, thin lines per seed.

    Nothing is written without rows. More than three replays put the legend below the panel.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves: dict[tuple, dict[str, dict[int, dict[int, float]]]] = defaultdict(
        lambda: defaultdict(lambda: defaultdict(dict)))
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
            label = f"{replay} ({len(by_seed)} seed{'s' if len(by_seed) != 1 else ''})"
            line, = ax.plot(range(1, n + 1), mean, color=color[replay], label=label)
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
    with atomic_path(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)
