"""DDPG, TD3 and SAC on normalised [observation, goal] inputs."""

from __future__ import annotations

from zarm_envs.trainer.agents.base import Agent
from zarm_envs.trainer.agents.ddpg import DDPG
from zarm_envs.trainer.agents.sac import SAC
from zarm_envs.trainer.agents.td3 import TD3
from zarm_envs.trainer.config import ALGOS, TrainConfig
from zarm_envs.trainer.errors import ConfigError

AGENTS: dict[str, type[Agent]] = {"ddpg": DDPG, "td3": TD3, "sac": SAC}


def make_agent(in_dim: int, action_dim: int, max_action: float, cfg: TrainConfig) -> Agent:
    """The agent named by ``cfg.algo``."""
    try:
        cls = AGENTS[cfg.algo]
    except KeyError:
        raise ConfigError(f"unknown algo {cfg.algo!r}; choose one of {', '.join(ALGOS)}") from None
    return cls(in_dim, action_dim, max_action, cfg)


__all__ = ["AGENTS", "DDPG", "SAC", "TD3", "Agent", "make_agent"]
