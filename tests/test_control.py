"""Control response: hand speed at full action, gripper timing, blocked gripper, grasp hold, scripted success."""

import numpy as np
import pytest

from tests.conftest import make
from zarm_envs.scripted import policy_for

ANCHOR_STEP = 0.033  # m per step at |a| = 1 (shared/reference/fetch-v4.md)


@pytest.mark.parametrize("axis", [0, 1, 2])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_full_action_moves_the_hand_about_33_mm_per_step(axis, sign):
    env = make("zarm_envs/FetchReach-v0")
    obs, _ = env.reset(seed=0)
    action = np.zeros(4, np.float32)
    action[axis] = sign
    steps = []
    for _ in range(3):
        before = obs["observation"][axis]
        obs, *_ = env.step(action)
        steps.append(sign * (obs["observation"][axis] - before))
    assert steps[0] == pytest.approx(0.030, abs=0.004)  # the anchor's first step
    for step in steps[1:]:
        assert step == pytest.approx(ANCHOR_STEP, rel=0.2)


def test_out_of_range_actions_are_clipped():
    a, b = make("zarm_envs/FetchPickAndPlace-v0"), make("zarm_envs/FetchPickAndPlace-v0")
    a.reset(seed=0), b.reset(seed=0)
    big, clipped = np.array([5.0, -3.0, 2.0, 9.0]), np.array([1.0, -1.0, 1.0, 1.0])
    np.testing.assert_array_equal(a.step(big)[0]["observation"], b.step(clipped)[0]["observation"])


def test_gripper_opens_within_two_steps_and_closes_within_three():
    env = make("zarm_envs/FetchPickAndPlace-v0")
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(obs["observation"][9:11], 0.0, atol=1e-6)
    for _ in range(2):
        obs, *_ = env.step(np.array([0, 0, 0, 1.0], np.float32))
    assert np.all(obs["observation"][9:11] >= 0.049)  # fully open: range 0..0.05 per finger
    for _ in range(3):
        obs, *_ = env.step(np.array([0, 0, 0, -1.0], np.float32))
    assert np.all(obs["observation"][9:11] <= 0.003)


@pytest.mark.parametrize("env_id", ["zarm_envs/FetchReach-v0", "zarm_envs/FetchPush-v0"])
def test_blocked_gripper_ignores_the_gripper_command(env_id):
    env = make(env_id)
    obs, _ = env.reset(seed=0)
    fingers = slice(3, 5) if "Reach" in env_id else slice(9, 11)
    for _ in range(5):
        obs, *_ = env.step(np.array([0, 0, 0, 1.0], np.float32))
    np.testing.assert_allclose(obs["observation"][fingers], 0.0, atol=1e-4)


@pytest.mark.parametrize("env_id", ["zarm_envs/FetchReach-v0", "zarm_envs/FetchPush-v0"])
def test_blocked_fingers_stay_shut_under_random_actions(env_id):
    """The anchor puts blocked fingers back at 0 after every step, whatever pushed them (table, cube)."""
    env = make(env_id)
    fingers = slice(3, 5) if "Reach" in env_id else slice(9, 11)
    rng = np.random.default_rng(0)
    for episode in range(4):
        env.reset(seed=episode)
        for _ in range(50):
            obs, *_ = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
            np.testing.assert_array_equal(obs["observation"][fingers], 0.0)


def test_hand_keeps_pointing_down():
    env = make("zarm_envs/FetchPush-v0")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    hand = env.unwrapped.data.body("fetch/hand")
    for _ in range(50):
        env.step(rng.uniform(-1, 1, 4).astype(np.float32))
        assert hand.xmat[8] > np.cos(np.radians(5))  # body z within 5 deg of world z


@pytest.mark.parametrize(
    "env_id, minimum",
    [("zarm_envs/FetchReach-v0", 0.95), ("zarm_envs/FetchPush-v0", 0.9), ("zarm_envs/FetchPickAndPlace-v0", 0.9)],
)
def test_scripted_controller_solves_the_task(env_id, minimum):
    env, policy = make(env_id), policy_for(env_id)
    wins = []
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        for _ in range(50):
            obs, _, _, _, info = env.step(policy(obs))
        wins.append(info["is_success"])
    assert np.mean(wins) >= minimum


def test_grasped_cube_stays_in_the_hand_at_full_speed():
    """Once lifted, the cube must survive full-speed reversals: a weaker grasp would make PickAndPlace harder
    to learn than Fetch's (`python -m benchmarks.envs.equivalence` compares the two sides on 100 seeds)."""
    env, policy = make("zarm_envs/FetchPickAndPlace-v0"), policy_for("zarm_envs/FetchPickAndPlace-v0")
    for seed in range(6):
        obs, _ = env.reset(seed=seed)
        rest = obs["observation"][3:6].copy()
        lifted = {**obs, "desired_goal": rest + [0.0, 0.0, 0.08]}
        for _ in range(30):
            obs, *_ = env.step(policy(lifted))
            lifted = {**obs, "desired_goal": lifted["desired_goal"]}
        assert obs["observation"][5] > rest[2] + 0.06, f"seed {seed}: the scripted grasp did not lift the cube"
        direction = np.array([np.cos(seed), np.sin(seed), 0.5])
        for sign in (1, 1, -1, -1, 1, 1, -1, -1):
            obs, *_ = env.step(np.array([*(sign * direction / np.linalg.norm(direction)), -1.0], np.float32))
        grip, cube = obs["observation"][0:3], obs["observation"][3:6]
        assert np.linalg.norm(cube - grip) < 0.03 and cube[2] > rest[2] + 0.02, f"seed {seed}: the cube slipped out"
