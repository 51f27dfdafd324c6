"""FetchSlide: the anchor's (gymnasium-robotics FetchSlide-v4) start, task distribution and low-friction puck."""

import numpy as np
import pytest

from tests.conftest import make
from zarm_envs.errors import InvalidOptionError

ANCHOR_START_GRIP = (1.01327, 0.74915, 0.41550)
"""FetchSlide-v4's settled grip position [m] (mujoco 3.11, gymnasium-robotics 1.4.2)."""
ANCHOR_RESETS = {
    0: ((0.92147, 0.65246), (1.60123, 0.99681, 0.42)),
    1: ((0.94210, 0.83888), (1.30037, 0.70315, 0.42)),
    2: ((1.07612, 0.66754), (1.47333, 0.88629, 0.42)),
    3: ((1.06084, 0.84041), (1.28379, 0.83828, 0.42)),
}
"""FetchSlide-v4's puck xy and goal after reset(seed) [m], read from the anchor."""


@pytest.fixture(scope="module")
def env():
    return make("zarm_envs/FetchSlide-v0")


def test_start_grip_is_the_anchors(env):
    np.testing.assert_allclose(env.unwrapped.initial_gripper_xpos, ANCHOR_START_GRIP, atol=1e-3)


@pytest.mark.parametrize("seed", sorted(ANCHOR_RESETS))
def test_same_seed_gives_the_anchors_puck_and_goal(env, seed):
    obs, _ = env.reset(seed=seed)
    puck, goal = ANCHOR_RESETS[seed]
    np.testing.assert_allclose(obs["observation"][3:5], puck, atol=1e-4)
    np.testing.assert_allclose(obs["desired_goal"], goal, atol=1e-4)


def test_distribution_puck_near_the_grip_goal_beyond_reach(env):
    pucks, goals = [], []
    for seed in range(300):
        obs, _ = env.reset(seed=seed)
        pucks.append(obs["observation"][3:6])
        goals.append(obs["desired_goal"])
    pucks, goals, start = np.array(pucks), np.array(goals), env.unwrapped.initial_gripper_xpos
    offset = pucks[:, :2] - start[:2]
    assert np.all(np.abs(offset) <= 0.1 + 1e-9) and np.all(np.linalg.norm(offset, axis=1) >= 0.1 - 1e-9)
    np.testing.assert_allclose(pucks[:, 2], 0.42, atol=1e-3)  # resting puck centre (anchor 0.41999)
    goal_offset = goals[:, :2] - start[:2] - [0.4, 0.0]
    assert np.all(np.abs(goal_offset) <= 0.3) and goal_offset.min() < -0.29 and goal_offset.max() > 0.29
    np.testing.assert_allclose(goals[:, 2], pucks[0, 2])
    assert (goals[:, 0] > env.unwrapped.robot.workspace_high[0]).mean() > 0.25  # beyond the hand's reach


def test_goal_option_may_lie_beyond_the_workspace_but_not_off_the_table(env):
    obs, _ = env.reset(seed=0, options={"goal": [1.85, 0.75, 0.42]})
    np.testing.assert_array_equal(obs["desired_goal"], [1.85, 0.75, 0.42])
    with pytest.raises(InvalidOptionError, match="goal"):
        env.reset(seed=0, options={"goal": [2.0, 0.75, 0.42]})


def test_a_struck_puck_slides_with_friction_0_1(env):
    """A puck launched at 1 m/s loses speed at about mu g = 0.98 m/s^2 (the table and puck friction 0.1)."""
    env.reset(seed=0, options={"object_pos": [1.3, 0.6]})
    u = env.unwrapped
    joint = u.model.joint("puck/object_free/")
    u.data.qvel[joint.dofadr[0]] = 1.0
    speeds = []
    for _ in range(10):
        obs, *_ = env.step(np.zeros(4, dtype=np.float32))
        o = obs["observation"]
        speeds.append(np.linalg.norm(o[14:16] + o[20:22]) / u.dt)
    deceleration = (speeds[1] - speeds[-1]) / (8 * u.dt)
    assert deceleration == pytest.approx(0.981, rel=0.15), speeds
