"""Episode ring buffer and HER relabelling: goals from t+1..T of the same episode, rewards recomputed, k."""

import numpy as np
import pytest

from zarm_envs.trainer.episode_buffer import EpisodeBuffer
from zarm_envs.trainer.errors import ReplayError
from zarm_envs.trainer.hindsight import HindsightRelabeller
from zarm_envs.trainer.normalizer import Normalizer

T = 5


def sparse_reward(achieved_goal, desired_goal):
    return -(np.linalg.norm(achieved_goal - desired_goal, axis=-1) > 0.05).astype(np.float32)


def episode(e: int):
    """Achieved goal at step t of episode e is (e, t, 0): every relabelled goal tells where it came from."""
    steps = np.arange(T + 1)
    ag = np.stack([np.full(T + 1, e), steps, np.zeros(T + 1)], axis=1).astype(np.float32)
    obs = np.concatenate([ag, np.ones((T + 1, 1))], axis=1).astype(np.float32)
    g = np.tile(np.array([e, 100.0, 0.0], dtype=np.float32), (T, 1))  # never achieved
    actions = np.full((T, 2), 0.1 * e, dtype=np.float32)
    return {"obs": obs, "ag": ag, "g": g, "actions": actions}


def filled_replay(n_episodes: int, capacity_episodes: int = 4) -> EpisodeBuffer:
    replay = EpisodeBuffer(capacity_episodes * T, T, obs_dim=4, goal_dim=3, action_dim=2)
    for e in range(n_episodes):
        replay.store_episode(**episode(e))
    return replay


def test_future_goals_come_from_later_steps_of_the_same_episode_and_rewards_are_recomputed():
    replay = filled_replay(3)
    sampler = HindsightRelabeller(replay, sparse_reward, "future", k=4)
    rng = np.random.default_rng(0)
    idx = rng.integers(0, replay.n_transitions, size=20000)
    b = sampler.batch(idx, rng)
    ep, t = np.divmod(idx, T)
    relabelled = b.relabelled
    # same episode, steps t+1..T (the next achieved goal included, the current one never)
    np.testing.assert_array_equal(b.goal[relabelled, 0], ep[relabelled])
    assert np.all(b.goal[relabelled, 1] >= t[relabelled] + 1) and np.all(b.goal[relabelled, 1] <= T)
    np.testing.assert_array_equal(b.future_t[relabelled], b.goal[relabelled, 1])
    # every step in t+1..T occurs, the next step included
    assert {int(s) for s in (b.goal[relabelled, 1] - t[relabelled])} == set(range(1, T + 1))
    # untouched goals are the stored desired goal
    np.testing.assert_array_equal(b.goal[~relabelled, 1], 100.0)
    # rewards recomputed from the next achieved goal: 0 exactly when the goal is ag[t + 1]
    np.testing.assert_array_equal(b.reward, sparse_reward(replay.ag[ep, t + 1], b.goal))
    np.testing.assert_array_equal(b.reward == 0, relabelled & (b.goal[:, 1] == t + 1))
    # the transition itself is the stored one
    np.testing.assert_array_equal(b.obs, replay.obs[ep, t])
    np.testing.assert_array_equal(b.next_obs, replay.obs[ep, t + 1])
    np.testing.assert_array_equal(b.action, replay.actions[ep, t])


@pytest.mark.parametrize("k, fraction", [(4, 0.8), (1, 0.5), (0, 0.0), (9, 0.9)])
def test_k_sets_the_relabelled_fraction(k, fraction):
    replay = filled_replay(2)
    sampler = HindsightRelabeller(replay, sparse_reward, "future", k=k)
    rng = np.random.default_rng(1)
    b = sampler.batch(rng.integers(0, replay.n_transitions, size=40000), rng)
    assert abs(b.relabelled.mean() - fraction) < 0.01


def test_final_and_episode_strategies():
    replay = filled_replay(2)
    rng = np.random.default_rng(2)
    idx = rng.integers(0, replay.n_transitions, size=5000)
    final = HindsightRelabeller(replay, sparse_reward, "final", k=4).batch(idx, rng)
    np.testing.assert_array_equal(final.goal[final.relabelled, 1], T)
    whole = HindsightRelabeller(replay, sparse_reward, "episode", k=4).batch(idx, rng)
    assert set(whole.goal[whole.relabelled, 1].astype(int).tolist()) == set(range(1, T + 1))
    with pytest.raises(ReplayError, match="unknown HER strategy 'past'"):
        HindsightRelabeller(replay, sparse_reward, "past")


def test_ring_buffer_wraps_around_and_keeps_the_newest_episodes():
    replay = filled_replay(7, capacity_episodes=3)  # episodes 0..6 into 3 slots -> 6, 4, 5
    assert replay.n_episodes == 3 and replay.n_transitions == 3 * T and replay.episodes_added == 7
    assert sorted(replay.ag[:, 0, 0].astype(int).tolist()) == [4, 5, 6]
    assert replay.next_slot == 7 % 3
    new = replay.store_episode(**episode(7))
    np.testing.assert_array_equal(new, np.arange(T, 2 * T))  # slot 1 overwritten
    clone = EpisodeBuffer(3 * T, T, 4, 3, 2)
    clone.load_state_dict(replay.state_dict())
    for name in ("obs", "ag", "g", "actions"):
        np.testing.assert_array_equal(getattr(clone, name), getattr(replay, name))
    assert clone.next_slot == replay.next_slot


def test_bad_episode_shape_names_the_array():
    replay = filled_replay(0)
    bad = episode(0)
    bad["g"] = bad["g"][:-1]
    with pytest.raises(ReplayError, match=r"episode g has shape \(4, 3\), expected \(5, 3\)"):
        replay.store_episode(**bad)


def test_normalizer_matches_numpy_and_clips():
    rng = np.random.default_rng(0)
    x = rng.normal(3.0, 2.0, size=(1000, 4))
    x[:, 3] = 7.0  # constant: std raised to eps
    norm = Normalizer(4, eps=0.01, clip=5.0)
    norm.update(x[:500])
    norm.update(x[500:])
    np.testing.assert_allclose(norm.mean, x.mean(0))
    np.testing.assert_allclose(norm.std[:3], x.std(0)[:3], rtol=1e-9)
    assert norm.std[3] == 0.01
    out = norm.normalize(np.array([[3.0, 3.0, 1e6, 7.0]]))
    assert out.dtype == np.float32 and out[0, 2] == 5.0 and out[0, 3] == 0.0
