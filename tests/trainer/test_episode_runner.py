"""The one episode runner (zarm_envs.episode): recording, frames, the observe hook and the episode's end."""

import gymnasium as gym
import numpy as np
import pytest

from tests.trainer._small import REACH
from zarm_envs.episode import run_episode


def test_records_observations_and_actions_and_stops_at_the_time_limit():
    env = gym.make(REACH)
    actions = np.random.default_rng(0).uniform(-1, 1, size=(60, 4)).astype(np.float32)
    step = iter(actions)
    episode = run_episode(env, lambda obs: next(step), seed=3, record=True)
    assert episode.steps == 50  # the TimeLimit of the Fetch ids
    assert episode.observations["observation"].shape == (51, 10)
    np.testing.assert_array_equal(episode.actions, actions[:50])
    # the same seed and actions replayed by hand give the same observations
    obs, _ = env.reset(seed=3)
    for t in range(50):
        np.testing.assert_array_equal(episode.observations["observation"][t], obs["observation"])
        obs, _, _, _, info = env.step(actions[t])
    assert episode.success == float(info["is_success"])


def test_max_steps_render_at_and_observe():
    env = gym.make(REACH, render_mode="rgb_array", width=32, height=32)
    seen = []
    episode = run_episode(env, lambda obs: np.zeros(4, dtype=np.float32), seed=0, max_steps=5, render_at={0, 5},
                          observe=lambda step, obs: seen.append(step))
    env.close()
    assert episode.steps == 5 and seen == [0, 1, 2, 3, 4, 5]
    assert len(episode.frames) == 2 and episode.frames[0].shape == (32, 32, 3)
    assert episode.observations == {} and episode.actions is None  # nothing recorded unless asked


def test_observe_may_stop_the_episode():
    def refuse_step_2(step, obs):
        if step == 2:
            raise RuntimeError("stop at 2")

    with pytest.raises(RuntimeError, match="stop at 2"):
        run_episode(gym.make(REACH), lambda obs: np.zeros(4, dtype=np.float32), seed=0, observe=refuse_step_2)
