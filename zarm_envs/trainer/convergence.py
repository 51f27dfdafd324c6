"""The declared convergence criterion: a trailing moving average of the test success that reaches a level and holds.

One place for it, so that ``zarm-train``'s epoch messages, ``curve.png`` and the learning-curve benchmark
(``python -m benchmarks.trainer.curves``) all read a curve the same way. With 20 test episodes an epoch's success
moves in steps of 0.05 and a single epoch proves little, hence the smoothing and the "holds" part.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass


def moving_average(curve: Sequence[float], window: int) -> list[float]:
    """Trailing moving average over up to ``window`` values (fewer at the start)."""
    if window < 1:
        raise ValueError(f"moving-average window must be >= 1, got {window}")
    # A fresh sum per epoch, not a running total: no rounding drift that could move a value across 0.9.
    return [sum(curve[max(0, i - window + 1): i + 1]) / (i + 1 - max(0, i - window + 1)) for i in range(len(curve))]


def epoch_reached_and_held(curve: Sequence[float], threshold: float, window: int) -> int | None:
    """First 1-based epoch whose trailing ``window``-epoch average is >= ``threshold`` and stays so up to the
    last epoch of ``curve``; None if the average is below it at the last epoch (or the curve is empty)."""
    first = None
    for i, value in enumerate(moving_average(curve, window)):
        if value >= threshold:
            first = i + 1 if first is None else first
        else:
            first = None
    return first


def first_at_least(curve: Sequence[float], threshold: float) -> int | None:
    """First 1-based epoch with a value >= ``threshold``; None if none."""
    return next((i + 1 for i, value in enumerate(curve) if value >= threshold), None)


@dataclass(frozen=True)
class ConvergenceReport:
    """Where a run stands on the criterion after its last epoch."""

    threshold: float
    window: int
    smoothed: float
    """The trailing average at the last epoch."""
    held_since: int | None
    """The epoch from which the average has been >= threshold, if it is now."""
    best: float
    """The highest trailing average so far, at best_epoch."""
    best_epoch: int

    def describe(self) -> str:
        """One line for the epoch message, e.g. 'MA5 0.93, >= 0.9 since epoch 12' or
        'MA5 0.41, best MA5 0.45 at epoch 98, not yet >= 0.9' (the best of the moving average)."""
        text = f"MA{self.window} {self.smoothed:.2f}"
        if self.held_since is not None:
            return f"{text}, >= {self.threshold:g} since epoch {self.held_since}"
        return f"{text}, best MA{self.window} {self.best:.2f} at epoch {self.best_epoch}, not yet >= {self.threshold:g}"


def convergence_report(curve: Sequence[float], threshold: float, window: int) -> ConvergenceReport:
    """The criterion applied to a test-success curve (one value per epoch, at least one)."""
    if not curve:
        raise ValueError("convergence needs at least one epoch of test success")
    smoothed = moving_average(curve, window)
    best_index = max(range(len(smoothed)), key=smoothed.__getitem__)
    return ConvergenceReport(threshold=threshold, window=window, smoothed=smoothed[-1],
                             held_since=epoch_reached_and_held(curve, threshold, window),
                             best=smoothed[best_index], best_epoch=best_index + 1)
