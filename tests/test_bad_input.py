"""Bad input gets a clear error naming the bad value; an unstable simulation is reported."""

import numpy as np
import pytest

from tests.conftest import make
from zarm_envs.errors import InvalidActionError, InvalidOptionError, SimulationUnstableError


@pytest.fixture
def push():
    env = make("zarm_envs/FetchPush-v0")
    env.reset(seed=0)
    return env


@pytest.mark.parametrize("action", [np.zeros(3), np.zeros(5), np.zeros((1, 4)), 0.5])
def test_wrong_action_shape(push, action):
    with pytest.raises(InvalidActionError, match=r"action must have shape \(4,\), got shape"):
        push.unwrapped.step(action)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_action(push, bad):
    with pytest.raises(InvalidActionError, match="action must be finite") as error:
        push.unwrapped.step(np.array([0.0, bad, 0.0, 0.0]))
    assert str(bad) in str(error.value)


def test_errors_are_value_errors(push):
    with pytest.raises(ValueError):
        push.unwrapped.step([0.0, 0.0])


def test_unknown_reset_option(push):
    with pytest.raises(InvalidOptionError, match=r"unknown reset option\(s\) \['object_position'\]"):
        push.reset(options={"object_position": [1.3, 0.7]})
    reach = make("zarm_envs/FetchReach-v0")
    with pytest.raises(InvalidOptionError, match=r"this task accepts \['goal'\]"):
        reach.reset(options={"object_pos": [1.3, 0.7]})


def test_object_outside_the_table(push):
    with pytest.raises(InvalidOptionError, match=r"'object_pos' = \[2.0, 0.7\] is outside the table top: allowed range"):
        push.reset(options={"object_pos": [2.0, 0.7]})
    with pytest.raises(InvalidOptionError, match="must have 2 values"):
        push.reset(options={"object_pos": [1.3]})
    with pytest.raises(InvalidOptionError, match="rest height"):
        push.reset(options={"object_pos": [1.3, 0.7, 0.9]})


def test_goal_outside_the_workspace(push):
    with pytest.raises(InvalidOptionError, match=r"'goal' = \[1.3, 0.7, 0.1\] is outside .* allowed range"):
        push.reset(options={"goal": [1.3, 0.7, 0.1]})
    reach = make("zarm_envs/FetchReach-v0")
    with pytest.raises(InvalidOptionError, match="outside the robot's workspace"):
        reach.reset(options={"goal": [0.0, 0.0, 0.0]})
    with pytest.raises(InvalidOptionError, match="outside"):
        reach.reset(options={"goal": [np.nan, 0.7, 0.6]})


def test_a_failed_reset_leaves_the_env_usable(push):
    with pytest.raises(InvalidOptionError):
        push.reset(options={"goal": [9.0, 9.0, 9.0]})
    _obs, _ = push.reset(seed=1)
    push.step(np.zeros(4, np.float32))


def test_unstable_simulation_is_reported_not_continued(push):
    inner = push.unwrapped
    inner.data.qvel[:] = 1e12  # diverged velocities: MuJoCo warns and resets its data
    with pytest.raises(SimulationUnstableError, match="MuJoCo warned"):
        push.step(np.zeros(4, np.float32))
    _obs, _ = push.reset(seed=0)  # reset clears the warning
    push.step(np.zeros(4, np.float32))


def test_unknown_env_arguments():
    with pytest.raises(ValueError, match="reward_type must be 'sparse' or 'dense', got 'shaped'"):
        make("zarm_envs/FetchPush-v0", reward_type="shaped")
    with pytest.raises(ValueError, match="unknown camera_name 'nope'; available cameras"):
        make("zarm_envs/FetchPush-v0", render_mode="rgb_array", camera_name="nope")
    with pytest.raises(ValueError, match="render_mode must be one of"):
        make("zarm_envs/FetchPush-v0", render_mode="video")
    with pytest.raises(TypeError):
        make("zarm_envs/FetchPush-v0", not_an_option=1)
