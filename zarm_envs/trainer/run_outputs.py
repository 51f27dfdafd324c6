"""Run outputs: progress.csv (rewritten from the history each epoch), TensorBoard scalars, curve.png, and
the terminal (progress bar and epoch messages)."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

from zarm_envs.atomic_write import atomic_path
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
        """progress.csv, atomically."""
        if not history:
            return
        fields = list(dict.fromkeys(k for row in history for k in row))
        with atomic_path(self.run_dir / "progress.csv") as tmp, open(tmp, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=fields)
            writer.writeheader()
            writer.writerows(history)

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
        try:
            with atomic_path(self.run_dir / "curve.png") as tmp:
                fig.savefig(tmp, format="png")
        finally:
            plt.close(fig)

    def close(self) -> None:
        """Flush and close TensorBoard."""
        if self.writer is not None:
            self.writer.close()


def _tb_key(key: str) -> str:
    return key if "/" in key else f"charts/{key}"


class Console:
    """The run's terminal output: a tqdm bar over the planned cycles (if asked for) and one-line messages.

    Args:
        total_cycles: Cycles of the whole run.
        done_cycles: Cycles already done (a resumed run).
        bar: Show the progress bar; without it, messages go to stdout.
    """

    def __init__(self, total_cycles: int, done_cycles: int, bar: bool = True) -> None:
        self.bar = None
        if bar:
            from tqdm import tqdm

            self.bar = tqdm(total=total_cycles, initial=done_cycles, unit="cycle", dynamic_ncols=True)

    def cycle_done(self, test_success: float, train_success: float, steps_per_s: float) -> None:
        """Advance the bar by one cycle and show the latest rates."""
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(test_success=f"{test_success:.2f}", train_success=f"{train_success:.2f}",
                                 SPS=f"{steps_per_s:.0f}")

    def say(self, message: str) -> None:
        """Print one line (above the bar, if there is one)."""
        if self.bar is not None:
            self.bar.write(message)
        else:
            print(message, flush=True)

    def close(self) -> None:
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()
