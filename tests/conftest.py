import os

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np
import pytest

import zarm_envs

FETCH_IDS = [i for i in zarm_envs.ENV_IDS if "/Fetch" in i]
OBJECT_IDS = [i for i in zarm_envs.ENV_IDS if "Reach" not in i]


@pytest.fixture(params=zarm_envs.ENV_IDS)
def env_id(request) -> str:
    return request.param


def fixed_actions(n: int = 50, seed: int = 0) -> np.ndarray:
    """A seeded sequence of in-range actions."""
    return np.random.default_rng(seed).uniform(-1, 1, size=(n, 4)).astype(np.float32)


def make(env_id: str, **kwargs):
    return gym.make(env_id, **kwargs)


def grip_site(env_id: str) -> str:
    """The site whose position is the observation's grip position."""
    return "zarm_s622/z_efg_100/tcp" if "ZArm" in env_id else "fetch/grip"
