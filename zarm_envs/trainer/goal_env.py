"""Making goal environments from an id (ours, Gymnasium's, or `module:Id`) and checking their interface."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from zarm_envs.trainer.errors import ConfigError

TRAIN_STREAM, TEST_STREAM, EVAL_STREAM = 0, 1, 2
"""Seed streams of `seed_for`: exploration episodes, the per-epoch test episodes, `zarm-eval`'s episodes."""


@dataclass(frozen=True)
class EnvSpec:
    """What the trainer needs to know about an env."""

    horizon: int
    obs_dim: int
    goal_dim: int
    action_dim: int
    max_action: float


def make_env(env_id: str, **kwargs: object) -> gym.Env:
    """``gym.make`` after importing zarm_envs and, for ``module:Id``, ``module``.

    Raises:
        ConfigError: the module cannot be imported, the id is not registered, or the env rejects ``kwargs``.
    """
    import zarm_envs

    name = env_id
    if ":" in env_id:
        module, name = env_id.split(":", 1)
        try:
            importlib.import_module(module)
        except ImportError as exc:
            raise ConfigError(f"env {env_id!r}: cannot import module {module!r} ({exc})") from exc
    try:
        return gym.make(name, **kwargs)
    except gym.error.Error as exc:
        raise ConfigError(f"unknown env id {name!r} ({exc}); registered zarm ids: {', '.join(zarm_envs.ENV_IDS)}") from exc
    except (TypeError, ValueError) as exc:
        if not kwargs:
            raise
        # An unknown keyword is a TypeError from the env's constructor; a bad value its own ValueError.
        raise ConfigError(f"env {name!r} rejected the keyword arguments {kwargs}: {exc}") from exc


def describe(env: gym.Env) -> EnvSpec:
    """Check that ``env`` is a fixed-horizon goal env with a symmetric Box action space; return its sizes."""
    space = env.observation_space
    keys = ("observation", "achieved_goal", "desired_goal")
    if not isinstance(space, gym.spaces.Dict) or any(k not in space.spaces for k in keys):
        raise ConfigError(f"env {env.spec.id if env.spec else env!r} is not a goal env: its observation space must "
                          f"be a Dict with keys {keys}, got {space}")
    if not hasattr(env.unwrapped, "compute_reward"):
        raise ConfigError(f"env {env.spec.id if env.spec else env!r} has no compute_reward(achieved_goal, desired_goal, info)")
    action = env.action_space
    if not isinstance(action, gym.spaces.Box) or not np.allclose(action.low, -action.high) or \
            not np.allclose(action.high, action.high.flat[0]):
        raise ConfigError(f"the trainer needs a symmetric Box action space with one bound, got {action}")
    horizon = env.spec.max_episode_steps if env.spec is not None else None
    if not horizon:
        raise ConfigError("the env has no max_episode_steps (TimeLimit); HER needs a fixed episode length")
    return EnvSpec(horizon=int(horizon), obs_dim=int(space["observation"].shape[0]),
                   goal_dim=int(space["desired_goal"].shape[0]), action_dim=int(action.shape[0]),
                   max_action=float(action.high.flat[0]))


def reward_fn(env: gym.Env) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """The env's batched reward as ``f(achieved_goal, desired_goal)``, called positionally with info=None:
    the goal-env convention fixes the order, not the names (gymnasium-robotics' Fetch calls its second
    parameter ``goal``)."""
    compute = env.unwrapped.compute_reward

    def reward(achieved_goal: np.ndarray, desired_goal: np.ndarray) -> np.ndarray:
        return compute(achieved_goal, desired_goal, None)

    return reward


def seed_for(seed: int, stream: int, index: int) -> int:
    """A reset seed for (run seed, stream: TRAIN_STREAM / TEST_STREAM / EVAL_STREAM, episode index): distinct
    and stable."""
    return int(np.random.SeedSequence([seed, stream, index]).generate_state(1)[0])
