"""Any goal env trains: compute_reward is called by position (gymnasium-robotics' Fetch names its second
parameter `goal`, not `desired_goal`)."""

import gymnasium as gym
import numpy as np

from tests.trainer._small import small_config
from zarm_envs.trainer.loop import train


class PointGoalEnv(gym.Env):
    """A point that moves by its action in 2-D; the goal is a point within 0.05 of which it should end."""

    def __init__(self):
        box = gym.spaces.Box(-5.0, 5.0, shape=(2,), dtype=np.float64)
        self.observation_space = gym.spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def _obs(self):
        return {"observation": self.pos.copy(), "achieved_goal": self.pos.copy(), "desired_goal": self.goal.copy()}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.pos = np.zeros(2)
        self.goal = self.np_random.uniform(-0.5, 0.5, size=2)
        return self._obs(), {}

    def step(self, action):
        self.pos = self.pos + 0.1 * np.clip(action, -1, 1)
        obs = self._obs()
        reward = float(self.compute_reward(obs["achieved_goal"], self.goal, {}))
        return obs, reward, False, False, {"is_success": reward == 0.0}

    def compute_reward(self, achieved_goal, goal, info):  # the name gymnasium-robotics' Fetch uses
        return -(np.linalg.norm(achieved_goal - goal, axis=-1) > 0.05).astype(np.float32)


gym.register("tests/PointGoal-v0", entry_point=PointGoalEnv, max_episode_steps=10)


def test_a_goal_env_whose_compute_reward_names_its_goal_parameter_goal_trains(tmp_path):
    cfg = small_config(tmp_path, env="tests/PointGoal-v0", algo="ddpg", epochs=1, cycles_per_epoch=4,
                       updates_per_cycle=2, batch_size=16, n_test_episodes=2)
    result = train(cfg)
    assert len(result.history) == 1
    assert result.history[0]["env_steps"] == 40
