"""The declared convergence criterion (trailing moving average that reaches a level and holds) on hand examples."""

import pytest

from zarm_envs.trainer.convergence import convergence_report, epoch_reached_and_held, first_at_least, moving_average


def test_moving_average_is_trailing_and_uses_fewer_epochs_at_the_start():
    assert moving_average([0.0, 1.0, 1.0, 0.0], 2) == [0.0, 0.5, 1.0, 0.5]
    assert moving_average([0.2, 0.4, 0.6], 5) == pytest.approx([0.2, 0.3, 0.4])
    with pytest.raises(ValueError, match="window must be >= 1, got 0"):
        moving_average([1.0], 0)


def test_held_means_from_that_epoch_to_the_last_one():
    curve = [0.0, 0.9, 0.9, 0.0, 0.9, 0.9, 0.9]
    assert epoch_reached_and_held(curve, 0.9, 1) == 5  # the crossing at epoch 2 did not hold
    assert epoch_reached_and_held(curve, 0.9, 2) == 6  # MA2 = 0.45 at epoch 5, 0.9 from epoch 6
    assert epoch_reached_and_held(curve + [0.5], 0.9, 1) is None  # below at the last epoch: not converged
    assert first_at_least(curve, 0.9) == 2 and first_at_least(curve, 0.95) is None


def test_ma5_at_exactly_the_threshold_counts():
    """Five epochs of 0.9 (18 of 20 test episodes) average to 0.9 exactly, not 0.8999999."""
    curve = [0.85, 0.95, 0.9, 0.9, 0.9, 0.9]
    assert moving_average(curve, 5)[-1] >= 0.9
    assert epoch_reached_and_held(curve, 0.9, 5) == 5


def test_report_says_where_the_run_stands():
    converged = convergence_report([0.1, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0], 0.9, 5)
    assert converged.held_since == 6 and converged.smoothed == pytest.approx(1.0)
    assert converged.describe() == "MA5 1.00, >= 0.9 since epoch 6"
    learning = convergence_report([0.0, 0.5, 1.0, 0.5], 0.9, 2)
    assert learning.held_since is None and (learning.best, learning.best_epoch) == (0.75, 3)
    assert learning.describe() == "MA2 0.75, best MA2 0.75 at epoch 3, not yet >= 0.9"
    with pytest.raises(ValueError, match="at least one epoch"):
        convergence_report([], 0.9, 5)
