"""DDPG, TD3 and SAC on normalised [observation, goal] inputs; each takes its own parameters."""

from __future__ import annotations

from zarm_envs.trainer.agents.base import Agent, AgentParams
from zarm_envs.trainer.agents.ddpg import DDPG, DDPGParams
from zarm_envs.trainer.agents.factory import AGENTS, agent_params, make_agent
from zarm_envs.trainer.agents.sac import SAC, SACParams
from zarm_envs.trainer.agents.td3 import TD3, TD3Params

__all__ = ["AGENTS", "DDPG", "SAC", "TD3", "Agent", "AgentParams", "DDPGParams", "SACParams", "TD3Params",
           "agent_params", "make_agent"]
