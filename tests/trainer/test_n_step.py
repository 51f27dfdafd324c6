"""n-step returns with HER: the sum of the next m = min(n, T - t) rewards for the sample's own (relabelled) goal,
bootstrapped from s_{t+m} with discount gamma^m; n = 1 is the one-step batch, draw for draw."""

import numpy as np
import pytest
import torch

from tests.trainer._batch import ACTION_DIM, IN_DIM, random_update_batch
from tests.trainer._small import small_config
from tests.trainer.test_replay import T, filled_replay, sparse_reward
from zarm_envs.trainer.agents import make_agent
from zarm_envs.trainer.config import TrainConfig
from zarm_envs.trainer.errors import ReplayError
from zarm_envs.trainer.hindsight import HindsightRelabeller
from zarm_envs.trainer.loop import train

GAMMA = 0.9


def hand_return(replay, ep: int, t: int, goal: np.ndarray, n: int) -> tuple[float, int]:
    """The n-step return by a plain loop over the episode (the reference for the vectorised sampler)."""
    m = min(n, T - t)
    total = sum(GAMMA**i * float(sparse_reward(replay.ag[ep, t + 1 + i], goal)) for i in range(m))
    return total, m


@pytest.mark.parametrize("n", [2, 3, 7])
def test_n_step_rewards_next_state_and_discount_match_a_loop_over_the_episode(n):
    replay = filled_replay(3)
    idx = np.random.default_rng(0).integers(0, replay.n_transitions, size=3000)
    relabeller = HindsightRelabeller(replay, sparse_reward, "future", k=4, n_step=n, gamma=GAMMA)
    b = relabeller.batch(idx, np.random.default_rng(1))
    ep, t = np.divmod(idx, T)
    expected = np.array([hand_return(replay, e, s, g, n) for e, s, g in zip(ep, t, b.goal, strict=True)])
    np.testing.assert_allclose(b.reward, expected[:, 0], rtol=1e-6, atol=1e-6)
    m = expected[:, 1].astype(int)
    np.testing.assert_array_equal(b.next_obs, replay.obs[ep, t + m])
    np.testing.assert_allclose(b.discount, GAMMA**m, rtol=1e-6)
    # near the episode's end the return is cut at T (a time limit: it still bootstraps, from s_T)
    assert np.all(m[t == T - 1] == 1) and np.all(m[t == 0] == min(n, T))
    # a relabelled goal met at step j pays 0 from there on: the return is larger than all -1s
    met = b.relabelled & (b.future_t <= t + m)
    all_minus_one = -(1 - GAMMA**m) / (1 - GAMMA)
    assert met.any() and np.all(b.reward[met] > all_minus_one[met] + 1e-6)


def test_one_step_is_the_plain_batch_draw_for_draw_and_n_step_draws_the_same_goals():
    replay = filled_replay(3)
    idx = np.random.default_rng(0).integers(0, replay.n_transitions, size=5000)
    plain = HindsightRelabeller(replay, sparse_reward, "future", k=4).batch(idx, np.random.default_rng(1))
    one = HindsightRelabeller(replay, sparse_reward, "future", k=4, n_step=1, gamma=GAMMA).batch(
        idx, np.random.default_rng(1))
    three = HindsightRelabeller(replay, sparse_reward, "future", k=4, n_step=3, gamma=GAMMA).batch(
        idx, np.random.default_rng(1))
    assert plain.discount is None and one.discount is None
    for name in ("goal", "reward", "next_obs", "future_t"):
        np.testing.assert_array_equal(getattr(one, name), getattr(plain, name))
    np.testing.assert_array_equal(three.goal, plain.goal)
    np.testing.assert_array_equal(three.future_t, plain.future_t)


def test_a_next_goal_terminal_sample_keeps_its_one_step_target():
    replay = filled_replay(3)
    idx = np.random.default_rng(0).integers(0, replay.n_transitions, size=5000)
    b = HindsightRelabeller(replay, sparse_reward, "future", k=4, next_goal_terminal=True, n_step=3,
                   gamma=GAMMA).batch(idx, np.random.default_rng(1))
    terminal = b.terminal > 0
    t = idx % T
    assert terminal.any()
    np.testing.assert_array_equal(b.reward[terminal], 0.0)
    np.testing.assert_allclose(b.discount[terminal], GAMMA)
    np.testing.assert_array_equal(b.next_obs[terminal], replay.obs[idx[terminal] // T, t[terminal] + 1])


@pytest.mark.parametrize("n_step", [0, -1, 2.5])
def test_a_bad_n_step_is_refused_by_name(n_step):
    with pytest.raises(ReplayError, match="n_step"):
        HindsightRelabeller(filled_replay(1), sparse_reward, n_step=n_step)
    if float(n_step).is_integer():
        with pytest.raises(Exception, match="n_step"):
            TrainConfig(n_step=int(n_step)).validate()


@pytest.mark.parametrize("algo", ["ddpg", "td3", "sac"])
def test_the_per_row_discount_replaces_gamma_in_the_target(algo):
    x, action, reward, next_x, weight = random_update_batch()
    n = len(x)

    def td(**kwargs):
        torch.manual_seed(1)
        agent = make_agent(IN_DIM, ACTION_DIM, 1.0, TrainConfig(algo=algo))
        torch.manual_seed(2)
        return agent.update(x, action, reward, next_x, weight, **kwargs)[0]

    gamma = TrainConfig().gamma
    np.testing.assert_allclose(td(discount=torch.full((n,), gamma)), td(), rtol=1e-6, atol=1e-7)
    zero = td(discount=torch.zeros(n))  # no bootstrap at all: the same as every sample terminal
    np.testing.assert_allclose(zero, td(terminal=torch.ones(n)), rtol=1e-6, atol=1e-7)
    assert not np.allclose(zero, td())


def test_three_step_td3_pher_learns_reach(tmp_path):
    """Measured: n_step=3 holds 1.0 from epoch 2 of the small Reach budget (n_step=1: epoch 3)."""
    cfg = small_config(tmp_path, algo="td3", replay="pher-rank", n_step=3, epochs=6, stop_success=0.9,
                       stop_patience=2)
    successes = [row["test_success"] for row in train(cfg).history]
    assert successes[-1] >= 0.9, successes
