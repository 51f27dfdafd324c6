"""The Z-Arm twin's controller, and random states near its task area, for the IK tests."""

from __future__ import annotations

import mink
import numpy as np
import pytest

from tests.conftest import make
from zarm_envs.ik import CartesianController
from zarm_envs.robots.zarm_s622 import HOME, TCP_DOWN_QUAT, ZArmS622


@pytest.fixture(scope="module")
def controller() -> CartesianController:
    env = make("ZArmPickAndPlace-v0")
    env.reset(seed=0)
    robot = env.unwrapped.robot
    assert isinstance(robot, ZArmS622)
    return robot.controller


def set_random_state(controller: CartesianController, rng: np.random.Generator) -> None:
    """A random reachable configuration near the task area and a target a few cm away."""
    q = controller.solve(
        HOME, rng.uniform((-0.42, -0.15, 0.0), (-0.17, 0.15, 0.24)),
        TCP_DOWN_QUAT, max_iterations=200, speed_limit="none", tolerance=1e-6,
    ).q
    q = q + rng.normal(0.0, 0.02, 6)
    configuration = controller.configuration
    qpos = configuration.q.copy()
    qpos[:6] = q
    configuration.update(qpos)
    target = configuration.data.site_xpos[controller._tcp] + rng.uniform(-0.06, 0.06, 3)
    target[2] = max(target[2], -0.01)  # some targets into the table: the collision rows become active
    controller.frame_task.set_target(
        mink.SE3.from_rotation_and_translation(mink.SO3(TCP_DOWN_QUAT), target)
    )
