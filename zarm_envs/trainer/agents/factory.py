"""The one place where a run's `TrainConfig` becomes an agent's own parameters."""

from __future__ import annotations

from zarm_envs.trainer.agents.base import Agent, AgentParams
from zarm_envs.trainer.agents.ddpg import DDPG, DDPGParams
from zarm_envs.trainer.agents.sac import SAC, SACParams
from zarm_envs.trainer.agents.td3 import TD3, TD3Params
from zarm_envs.trainer.config import ALGOS, TrainConfig
from zarm_envs.trainer.errors import ConfigError

AGENTS: dict[str, type[Agent]] = {"ddpg": DDPG, "td3": TD3, "sac": SAC}


def agent_params(cfg: TrainConfig) -> AgentParams:
    """The parameters of the agent named by ``cfg.algo``, read from the run's config."""
    shared = {"hidden": tuple(cfg.hidden), "init": cfg.init, "lr_actor": cfg.lr_actor, "lr_critic": cfg.lr_critic,
              "gamma": cfg.gamma, "polyak": cfg.polyak, "random_eps": cfg.resolved_random_eps(), "device": cfg.device}
    if cfg.algo == "ddpg":
        return DDPGParams(**shared, action_l2=cfg.action_l2, noise_eps=cfg.noise_eps)
    if cfg.algo == "td3":
        return TD3Params(**shared, action_l2=cfg.action_l2, noise_eps=cfg.noise_eps, target_noise=cfg.td3_target_noise,
                         noise_clip=cfg.td3_noise_clip, policy_delay=cfg.td3_policy_delay)
    if cfg.algo == "sac":
        return SACParams(**shared, alpha=cfg.sac_alpha)
    raise ConfigError(f"unknown algo {cfg.algo!r}; choose one of {', '.join(ALGOS)}")


def make_agent(in_dim: int, action_dim: int, max_action: float, cfg: TrainConfig) -> Agent:
    """The agent named by ``cfg.algo`` for inputs of size ``in_dim`` and actions in [-max_action, max_action]."""
    params = agent_params(cfg)
    return AGENTS[cfg.algo](in_dim, action_dim, max_action, params)
