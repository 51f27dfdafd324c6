"""The frame residual is mink's FrameTask residual, bit for bit."""

from __future__ import annotations

import mink
import numpy as np
import pytest

from tests.ik.conftest import set_random_state
from zarm_envs.ik import SiteFrameResidual


def test_frame_residual_is_minks_bit_for_bit(controller) -> None:
    rng = np.random.default_rng(3)
    residual = controller.qp.frame_residual
    for _ in range(50):
        set_random_state(controller, rng)
        ours = residual.compute(controller.configuration)
        reference = controller.frame_task.compute_qp_residual(controller.configuration)
        np.testing.assert_array_equal(ours[0], reference[0])
        np.testing.assert_array_equal(ours[1], reference[1])
        assert ours[2] == reference[2]


def test_frame_residual_with_weights_other_than_one_is_minks(controller) -> None:
    rng = np.random.default_rng(4)
    task = mink.FrameTask(controller.frame_task.frame_name, "site", position_cost=2.0, orientation_cost=0.5,
                          gain=0.7, lm_damping=1.0)
    residual = SiteFrameResidual(task, controller.model, controller._tcp)
    for _ in range(10):
        set_random_state(controller, rng)
        task.set_target(controller.frame_task.transform_target_to_world)
        ours = residual.compute(controller.configuration)
        reference = task.compute_qp_residual(controller.configuration)
        for a, b in zip(ours[:2], reference[:2]):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-15)
        assert ours[2] == pytest.approx(reference[2], rel=1e-12)


def test_frame_residual_refuses_a_task_on_another_frame(controller) -> None:
    task = mink.FrameTask(controller.frame_task.frame_name, "body", position_cost=1.0, orientation_cost=1.0)
    with pytest.raises(ValueError, match="the frame task must be on site"):
        SiteFrameResidual(task, controller.model, controller._tcp)
