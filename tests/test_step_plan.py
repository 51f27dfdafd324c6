"""The Z-Arm twin's control step: IK's plan, handed to the servos and streamed as a linear ramp."""

from __future__ import annotations

import numpy as np
import pytest

from tests.conftest import make
from zarm_envs.robots.step_plan import SERVO_PERIOD_SUBSTEPS, StepPlan, linear_ramp


def test_linear_ramp_streams_evenly_and_ends_on_the_target_at_rest() -> None:
    start, target = np.zeros(6), np.linspace(-0.3, 0.2, 6)
    setpoints = linear_ramp(start, target, n_substeps=21, timestep=0.002)
    assert setpoints.substeps == [SERVO_PERIOD_SUBSTEPS] * 9 + [3]  # the last set-point takes the remainder
    np.testing.assert_allclose(np.diff(setpoints.positions, axis=0), np.tile(target / 10, (9, 1)), atol=1e-15)
    np.testing.assert_array_equal(setpoints.positions[-1], target)
    np.testing.assert_allclose(setpoints.velocities[:-1], np.tile(target / (21 * 0.002), (9, 1)))
    np.testing.assert_array_equal(setpoints.velocities[-1], 0.0)


def test_a_step_shorter_than_a_servo_period_holds_the_target() -> None:
    setpoints = linear_ramp(np.zeros(6), np.ones(6), n_substeps=1, timestep=0.002)
    np.testing.assert_array_equal(setpoints.positions, np.ones((1, 6)))
    np.testing.assert_array_equal(setpoints.velocities, np.zeros((1, 6)))
    assert setpoints.substeps == [1]


def test_each_step_executes_its_plan_from_where_the_last_one_ended() -> None:
    env = make("ZArmPickAndPlace-v0").unwrapped
    env.reset(seed=0)
    robot, data = env.robot, env.data
    assert robot.last_plan is None
    previous_target = data.ctrl[robot._position_ctrl].copy()
    for action in np.random.default_rng(0).uniform(-1.0, 1.0, (5, 4)):
        *_, info = env.step(action)
        plan = robot.last_plan
        np.testing.assert_array_equal(plan.joint_start, previous_target)
        np.testing.assert_array_equal(data.ctrl[robot._position_ctrl], plan.joint_target)
        np.testing.assert_array_equal(data.ctrl[robot._velocity_ctrl], 0.0)
        assert data.ctrl[robot._finger_act][0] == plan.finger_setpoint
        np.testing.assert_array_equal(info["tcp_target_pos"], plan.tcp_target)
        assert info["ik_residual"] == plan.ik.position_error
        previous_target = plan.joint_target


def test_a_plan_checks_its_shapes() -> None:
    with pytest.raises(ValueError) as error:
        StepPlan(np.zeros(6), np.zeros(5), None, None, np.zeros(3))
    assert str(error.value) == ("a StepPlan needs 6 joint start and target positions and a 3D TCP target, "
                                "got shapes (6,), (5,) and (3,)")
