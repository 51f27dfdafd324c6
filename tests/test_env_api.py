"""Gymnasium and goal-env API conformance of every registered id."""

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import zarm_envs
from tests.conftest import fixed_actions, make


def test_registered_ids_and_spec():
    assert len(zarm_envs.ENV_IDS) >= 6
    for env_id in zarm_envs.ENV_IDS:
        spec = gym.spec(env_id)
        assert spec.max_episode_steps == 50


def test_check_env_with_warnings_as_errors(env_id):
    env = make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_spaces_and_dtypes(env_id):
    env = make(env_id)
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
    n = 10 if "Reach" in env_id else 25
    obs, info = env.reset(seed=3)
    assert info == {}
    assert obs["observation"].shape == (n,) and obs["observation"].dtype == np.float64
    for key in ("achieved_goal", "desired_goal"):
        assert obs[key].shape == (3,) and obs[key].dtype == np.float64
    obs, _reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert terminated is False and truncated is False
    assert set(info) >= {"is_success"} and info["is_success"].dtype == np.float32


def test_same_seed_same_50_steps(env_id):
    runs = []
    for _ in range(2):
        env = make(env_id)
        obs, _ = env.reset(seed=42)
        trajectory = [obs["observation"].copy()]
        for action in fixed_actions(50):
            obs, reward, *_ = env.step(action)
            trajectory.append(np.r_[obs["observation"], obs["desired_goal"], reward])
        runs.append(np.concatenate(trajectory))
    np.testing.assert_array_equal(runs[0], runs[1])


def test_episode_is_truncated_after_50_steps_and_never_terminated(env_id):
    env = make(env_id)
    env.reset(seed=0)
    for t, action in enumerate(fixed_actions(50)):
        _, _, terminated, truncated, _ = env.step(action)
        assert not terminated
        assert truncated == (t == 49)


def test_pickle_round_trip_continues_identically(env_id):
    env = make(env_id)
    env.reset(seed=7)
    for action in fixed_actions(10, seed=1):
        env.step(action)
    copy = pickle.loads(pickle.dumps(env))
    for action in fixed_actions(10, seed=2):
        a, b = env.step(action), copy.step(action)
        np.testing.assert_array_equal(a[0]["observation"], b[0]["observation"])
        assert a[1] == b[1]
    np.testing.assert_array_equal(env.reset()[0]["desired_goal"], copy.reset()[0]["desired_goal"])


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_vector_envs_step(mode):
    envs = gym.make_vec("zarm_envs/FetchPush-v0", num_envs=2, vectorization_mode=mode)
    obs, _ = envs.reset(seed=0)
    assert obs["observation"].shape == (2, 25)
    for _ in range(3):
        obs, reward, _terminated, _truncated, info = envs.step(envs.action_space.sample())
    assert reward.shape == (2,) and info["is_success"].shape == (2,)
    if mode == "sync":
        rewards = envs.call("compute_reward", obs["achieved_goal"], obs["desired_goal"], {})
        np.testing.assert_array_equal(np.squeeze(rewards[0]), reward)
    envs.close()


def test_goal_methods_by_keyword_on_batches_equal_step_rewards(env_id):
    env = make(env_id)
    env.reset(seed=11)
    achieved, desired, rewards, successes = [], [], [], []
    for action in fixed_actions(50, seed=5):
        obs, reward, _, _, info = env.step(action)
        achieved.append(obs["achieved_goal"])
        desired.append(obs["desired_goal"])
        rewards.append(reward)
        successes.append(info["is_success"])
    inner = env.unwrapped
    batch = inner.compute_reward(achieved_goal=np.array(achieved), desired_goal=np.array(desired), info=None)
    np.testing.assert_array_equal(batch, np.array(rewards))
    # Any leading batch shape works, as HER samplers need.
    grid = inner.compute_reward(
        achieved_goal=np.array(achieved).reshape(5, 10, 3), desired_goal=np.array(desired).reshape(5, 10, 3), info={}
    )
    np.testing.assert_array_equal(grid.ravel(), np.array(rewards))
    assert inner.compute_terminated(achieved_goal=achieved[0], desired_goal=desired[0], info={}) is False
    expected_success = (np.linalg.norm(np.array(achieved) - np.array(desired), axis=-1) < 0.05).astype(np.float32)
    np.testing.assert_array_equal(np.array(successes), expected_success)


def test_sparse_and_dense_rewards():
    sparse = make("zarm_envs/FetchReach-v0").unwrapped
    dense = make("zarm_envs/FetchReachDense-v0").unwrapped
    a = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    b = np.array([[0.0, 0.0, 0.049], [0.0, 0.06, 0.0]])
    np.testing.assert_array_equal(sparse.compute_reward(a, b, None), np.array([0.0, -1.0], np.float32))
    assert sparse.compute_reward(a, b, None).dtype == np.float32
    np.testing.assert_allclose(dense.compute_reward(a, b, None), [-0.049, -0.06])
