"""Reset statistics over 1000 seeded resets, against the anchor's distribution (shared/reference)."""

import numpy as np
import pytest

from tests.conftest import make

N = 1000
START_IN_AIR = np.array([1.3418, 0.7491, 0.5347])
START_PUSH = np.array([1.3631, 0.7491, 0.4160])


def resets(env_id: str):
    env = make(env_id)
    out = [env.reset(seed=seed)[0] for seed in range(N)]
    return np.array([o["observation"] for o in out]), np.array([o["desired_goal"] for o in out])


@pytest.mark.parametrize(
    "env_id, start",
    [("zarm_envs/FetchReach-v0", START_IN_AIR), ("zarm_envs/FetchPush-v0", START_PUSH),
     ("zarm_envs/FetchPickAndPlace-v0", START_IN_AIR)],
)
def test_start_grip_position(env_id, start):
    obs, _ = resets(env_id)
    assert np.ptp(obs[:, 0:3], axis=0).max() < 1e-9  # the same settled start every time
    assert np.linalg.norm(obs[0, 0:3] - start) < 0.01


def test_reach_goals():
    obs, goals = resets("zarm_envs/FetchReach-v0")
    offset = goals - obs[:, 0:3]
    assert np.all(np.abs(offset) <= 0.15)
    assert np.all(offset.min(axis=0) < -0.14) and np.all(offset.max(axis=0) > 0.14)
    assert np.mean(np.linalg.norm(offset, axis=1) < 0.05) == pytest.approx(0.02, abs=0.01)  # anchor 2.0 %


@pytest.mark.parametrize("env_id", ["zarm_envs/FetchPush-v0", "zarm_envs/FetchPickAndPlace-v0"])
def test_object_starts(env_id):
    obs, _ = resets(env_id)
    offset = obs[:, 3:5] - obs[:, 0:2]
    assert np.all(np.abs(offset) <= 0.15 + 1e-9)
    assert np.all(np.linalg.norm(offset, axis=1) >= 0.10 - 1e-9)
    assert offset.min() < -0.145 and offset.max() > 0.145
    np.testing.assert_allclose(obs[:, 5], 0.4249, atol=0.002)  # resting cube centre
    np.testing.assert_allclose(obs[:, 11:14], 0.0, atol=1e-3)  # flat


def test_push_goals_lie_on_the_table():
    obs, goals = resets("zarm_envs/FetchPush-v0")
    np.testing.assert_allclose(goals[:, 2], obs[:, 5], atol=1e-9)
    assert np.all(np.abs(goals[:, :2] - obs[:, 0:2]) <= 0.15)


def test_about_half_of_pick_and_place_goals_are_in_the_air():
    obs, goals = resets("zarm_envs/FetchPickAndPlace-v0")
    rest = obs[0, 5]
    lift = goals[:, 2] - rest
    in_air = lift > 1e-9
    assert in_air.mean() == pytest.approx(0.5, abs=0.05)
    assert lift.min() >= -1e-9 and lift.max() <= 0.45 and lift.max() > 0.43
    assert goals[:, 2].max() == pytest.approx(0.874, abs=0.01)


def test_reset_options_set_object_and_goal():
    env = make("zarm_envs/FetchPickAndPlace-v0")
    obs, _ = env.reset(seed=0, options={"object_pos": [1.2, 0.6], "goal": [1.4, 0.8, 0.6]})
    np.testing.assert_allclose(obs["observation"][3:5], [1.2, 0.6], atol=1e-9)
    np.testing.assert_array_equal(obs["desired_goal"], [1.4, 0.8, 0.6])
    obs, _ = env.reset(options={"object_pos": [1.25, 0.7, 0.42489]})
    np.testing.assert_allclose(obs["observation"][3:5], [1.25, 0.7], atol=1e-9)
    reach = make("zarm_envs/FetchReach-v0")
    obs, _ = reach.reset(seed=0, options={"goal": [1.3, 0.7, 0.6]})
    np.testing.assert_array_equal(obs["desired_goal"], [1.3, 0.7, 0.6])
