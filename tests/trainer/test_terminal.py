"""DRLib's variant: a sample relabelled with the very next achieved goal is terminal (target = its reward)."""

import numpy as np
import pytest
import torch

from tests.trainer._batch import ACTION_DIM, IN_DIM, random_update_batch
from tests.trainer.test_replay import T, filled_replay, sparse_reward
from zarm_envs.trainer.agents import make_agent
from zarm_envs.trainer.config import TrainConfig
from zarm_envs.trainer.hindsight import HindsightRelabeller


def test_only_samples_relabelled_with_the_next_achieved_goal_are_terminal():
    replay = filled_replay(3)
    idx = np.random.default_rng(0).integers(0, replay.n_transitions, size=20000)
    relabeller = HindsightRelabeller(replay, sparse_reward, "future", k=4, next_goal_terminal=True)
    b = relabeller.batch(idx, np.random.default_rng(1))
    t = idx % T
    expected = b.relabelled & (b.future_t == t + 1)
    np.testing.assert_array_equal(b.terminal, expected.astype(np.float32))
    assert 0.1 < expected.mean() < 0.5  # with T = 5 about 0.8 * mean(1 / (T - t)) = 0.37
    np.testing.assert_array_equal(b.reward[expected], 0.0)  # the goal is met: target = 0 exactly
    # the default (baselines) marks nothing and draws the same batch from the same random stream
    plain = HindsightRelabeller(replay, sparse_reward, "future", k=4).batch(idx, np.random.default_rng(1))
    assert plain.terminal is None
    np.testing.assert_array_equal(plain.goal, b.goal)


@pytest.mark.parametrize("algo", ["ddpg", "td3", "sac"])
def test_a_terminal_sample_does_not_bootstrap_and_none_equals_no_terminal(algo):
    x, action, reward, next_x, weight = random_update_batch()
    n = len(x)

    def fresh():
        torch.manual_seed(1)
        return make_agent(IN_DIM, ACTION_DIM, 1.0, TrainConfig(algo=algo))

    agent = fresh()
    critic = agent.critic if algo == "ddpg" else agent.critic1
    with torch.no_grad():
        q_before = critic(x, action).numpy()
    td_abs, _ = agent.update(x, action, reward, next_x, weight, terminal=torch.ones(n))
    # every sample terminal: the TD error is r - Q(x, a) with no next-state term at all
    np.testing.assert_allclose(td_abs, np.abs(reward.numpy() - q_before), rtol=1e-5, atol=1e-6)

    torch.manual_seed(2)
    none_td, _ = fresh().update(x, action, reward, next_x, weight)
    torch.manual_seed(2)
    zero_td, _ = fresh().update(x, action, reward, next_x, weight, terminal=torch.zeros(n))
    np.testing.assert_allclose(none_td, zero_td, rtol=1e-6, atol=1e-7)
    assert not np.allclose(none_td, td_abs)  # the bootstrap term matters on these inputs
