"""The step-wide joint-speed budget: mink's VelocityLimit when nothing is used, the rest of it otherwise."""

from __future__ import annotations

import mink
import numpy as np


def test_step_velocity_limit_is_minks_velocity_limit_before_any_motion(controller) -> None:
    step, dt = controller.step_velocity_limit, controller.control_dt
    step.used[:] = 0.0
    ours = step.compute_qp_inequalities(controller.configuration, dt)
    reference = mink.VelocityLimit.compute_qp_inequalities(controller.iteration_velocity_limit,
                                                           controller.configuration, dt)
    np.testing.assert_array_equal(ours.G, reference.G)
    np.testing.assert_array_equal(ours.h, reference.h)


def test_step_velocity_limit_keeps_the_sum_of_displacements_within_the_budget(controller) -> None:
    step, dt = controller.step_velocity_limit, controller.control_dt
    budget = dt * step.limit
    step.used[:] = np.r_[budget[:3] * 0.75, -budget[3:] * 1.5]  # the last three moved back past their budget
    try:
        constraint = step.compute_qp_inequalities(controller.configuration, dt)
    finally:
        step.used[:] = 0.0
    n = len(budget)
    np.testing.assert_allclose(constraint.h[:3], 0.25 * budget[:3])  # forward: what is left
    np.testing.assert_allclose(constraint.h[n:n + 3], 1.75 * budget[:3])  # backward: the budget and the rest
    np.testing.assert_allclose(constraint.h[3:n], 2.5 * budget[3:])  # forward: back to the start and the budget
    np.testing.assert_array_equal(constraint.h[n + 3:], 0.0)  # backward past the budget: none (never negative)
