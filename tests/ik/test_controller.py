"""The controller's solve loop: it reaches targets, keeps the step's speed budget, and checks its arguments."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from zarm_envs.ik import CartesianController
from zarm_envs.robots.zarm_s622 import HOME, TCP_DOWN_QUAT


def test_solve_reaches_targets_in_the_task_area(controller) -> None:
    rng = np.random.default_rng(1)
    for _ in range(20):
        target = rng.uniform((-0.42, -0.15, 0.02), (-0.17, 0.15, 0.24))
        result = controller.solve(HOME, target, TCP_DOWN_QUAT, max_iterations=200, speed_limit="none", tolerance=1e-6)
        assert result.position_error < 1e-4  # what `ZArmS622.start_joint_positions` accepts
        assert np.linalg.norm(controller.tcp_position(result.q) - target) == pytest.approx(result.position_error)


def test_a_step_limited_solve_moves_each_joint_at_most_its_speed_over_one_step(controller) -> None:
    start = controller.solve(HOME, (-0.3, 0.0, 0.1), TCP_DOWN_QUAT, max_iterations=200, speed_limit="none").q
    far = controller.solve(start, (-0.3, 0.0, 0.3), TCP_DOWN_QUAT, speed_limit="step")
    budget = controller.control_dt * controller.step_velocity_limit.limit
    assert np.all(np.abs(far.q - start) <= budget + 1e-9)
    assert far.position_error > 0.05  # too far for one step's speeds


def test_solve_names_the_valid_speed_limits(controller) -> None:
    with pytest.raises(ValueError) as error:
        controller.solve(HOME, (-0.3, 0.0, 0.1), TCP_DOWN_QUAT, speed_limit="fast")
    assert str(error.value) == "speed_limit must be 'iteration', 'step' or 'none', got 'fast'"


def test_controller_checks_the_lengths_of_its_joint_arguments() -> None:
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body><joint name="hinge"/><geom size="0.1"/><site name="tcp"/></body>'
        '</worldbody></mujoco>'
    )
    with pytest.raises(ValueError) as error:
        CartesianController(model, "tcp", ["hinge"], [1.0, 2.0], 0.04, [0.0])
    assert str(error.value) == "arm_joints (1), max_joint_speeds (2) and posture (1) must have the same length"
