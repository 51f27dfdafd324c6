"""Run outputs: progress.csv (rewritten from the history each epoch), TensorBoard scalars, curve.png."""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path
from typing import Any

from zarm_envs.trainer.convergence import convergence_report, moving_average


class RunLogger:
    """Writes one row per epoch.

    Args:
        run_dir: Output folder.
        tensorboard: Also write TensorBoard event files to run_dir/tb.
        converge_success: The curve marks where the moving average of the test success reached this level
            and has held it since.
        converge_window: Epochs in that moving average.
    """

    def __init__(self, run_dir: str | Path, tensorboard: bool = True, converge_success: float = 0.9,
                 converge_window: int = 5) -> None:
        self.run_dir = Path(run_dir)
        self.converge_success = converge_success
        self.converge_window = converge_window
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.writer = None
        if tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            self.writer = SummaryWriter(str(self.run_dir / "tb"))

    def log_epoch(self, history: list[dict[str, Any]], title: str) -> None:
        """Write the CSV and the curve from the whole history and the last row to TensorBoard."""
        self.write_csv(history)
        self.write_curve(history, title)
        if self.writer is not None and history:
            row = history[-1]
            for key, value in row.items():
                if key != "epoch" and isinstance(value, (int, float)):
                    self.writer.add_scalar(_tb_key(key), value, global_step=int(row["env_steps"]))
            self.writer.flush()

    def write_csv(self, history: list[dict[str, Any]]) -> None:
        """progress.csv, atomically (tmp then os.replace)."""
        if not history:
            return
        fields = list(dict.fromkeys(k for row in history for k in row))
        path = self.run_dir / "progress.csv"
        tmp = path.with_suffix(".csv.tmp")
        with open(tmp, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=fields)
            writer.writeheader()
            writer.writerows(history)
        os.replace(tmp, path)

    def write_curve(self, history: list[dict[str, Any]], title: str) -> None:
        """curve.png: test success, its moving average and where that reached the convergence level and has
        held it since, train success; env steps on the top axis."""
        if not history:
            return
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.ticker

        epochs = [row["epoch"] for row in history]
        test = [row["test_success"] for row in history]
        fig, ax = plt.subplots(figsize=(6, 3.6), dpi=110)
        ax.plot(epochs, test, "o-", markersize=3, alpha=0.7, label="test (deterministic)")
        ax.plot(epochs, [row["train_success"] for row in history], ".--", alpha=0.5, label="train (exploring)")
        if not any(math.isnan(value) for value in test):  # the run has test episodes
            report = convergence_report(test, self.converge_success, self.converge_window)
            ax.plot(epochs, moving_average(test, self.converge_window), "-", linewidth=2,
                    label=f"test, MA{self.converge_window}")
            ax.axhline(self.converge_success, color="grey", linestyle=":", linewidth=1)
            if report.held_since is not None:
                ax.axvline(epochs[report.held_since - 1], color="black", linestyle="--", linewidth=1,
                           label=f"MA{self.converge_window} >= {self.converge_success:g} since epoch "
                                 f"{epochs[report.held_since - 1]}")
        ax.set_xlabel("epoch")
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.set_ylabel("success rate")
        ax.set_ylim(-0.03, 1.03)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        steps_per_epoch = history[-1]["env_steps"] / max(1, history[-1]["epoch"])
        top = ax.secondary_xaxis("top", functions=(lambda e: e * steps_per_epoch / 1e3,
                                                   lambda s: s * 1e3 / steps_per_epoch))
        top.set_xlabel("env steps [thousands]")
        ax.set_title(title, fontsize=9)
        fig.tight_layout()
        path = self.run_dir / "curve.png"
        tmp = self.run_dir / "curve.tmp.png"
        fig.savefig(tmp)
        plt.close(fig)
        os.replace(tmp, path)

    def close(self) -> None:
        """Flush and close TensorBoard."""
        if self.writer is not None:
            self.writer.close()


def _tb_key(key: str) -> str:
    return key if "/" in key else f"charts/{key}"
