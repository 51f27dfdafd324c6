"""DDPG (Lillicrap et al. 2016) with HER's conventions: clipped targets, action L2, IS-weighted critic."""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from zarm_envs.trainer.agents.base import Agent, AgentParams, adam, frozen
from zarm_envs.trainer.networks import Critic, DeterministicActor


@dataclass(frozen=True)
class DDPGParams(AgentParams):
    """DDPG's parameters."""

    action_l2: float
    """Weight of the L2 penalty on the actor's (normalised) actions."""
    noise_eps: float
    """Standard deviation of the Gaussian exploration noise, as a fraction of the action bound."""


class DDPG(Agent):
    """Deterministic actor, one critic, target networks for both."""

    params: DDPGParams

    def __init__(self, in_dim: int, action_dim: int, max_action: float, params: DDPGParams) -> None:
        super().__init__(in_dim, action_dim, max_action, params)
        p = params
        self.actor = DeterministicActor(in_dim, action_dim, p.hidden, max_action, p.init).to(self.device)
        self.critic = Critic(in_dim, action_dim, p.hidden, max_action, p.init).to(self.device)
        self.actor_target = copy.deepcopy(self.actor)
        self.critic_target = copy.deepcopy(self.critic)
        self.actor_opt = adam(self.actor.parameters(), lr=p.lr_actor)
        self.critic_opt = adam(self.critic.parameters(), lr=p.lr_critic)

    def act(self, x: np.ndarray, explore: bool, rng: np.random.Generator,
            noise: np.ndarray | None = None) -> np.ndarray:
        with torch.no_grad():
            action = self.actor(self.tensor(x)).cpu().numpy().astype(np.float64)
        return self.gaussian_exploration(action, self.params.noise_eps, rng, noise) if explore else action

    def update(self, x: torch.Tensor, action: torch.Tensor, reward: torch.Tensor, next_x: torch.Tensor,
               weight: torch.Tensor, terminal: torch.Tensor | None = None,
               discount: torch.Tensor | None = None) -> tuple[np.ndarray, dict[str, float]]:
        # Critic: y = clip(r + gamma Q'(x', pi'(x'))), loss = mean(w * (y - Q)^2).
        with torch.no_grad():
            y = self.td_target(reward, self.critic_target(next_x, self.actor_target(next_x)), terminal, discount)
        delta = y - self.critic(x, action)
        critic_loss = (weight * delta.pow(2)).mean()
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()

        # Actor (unweighted): maximise Q(x, pi(x)) with an L2 penalty on the normalised action.
        pi = self.actor(x)
        with frozen(self.critic):
            actor_loss = -self.critic(x, pi).mean() + self.params.action_l2 * (pi / self.max_action).pow(2).mean()
        self.actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward()
        self.actor_opt.step()

        self.n_updates += 1
        td_abs = delta.detach().abs().cpu().numpy()
        return td_abs, {"losses/qf1_loss": critic_loss.item(), "losses/actor_loss": actor_loss.item()}

    def modules(self) -> dict[str, nn.Module]:
        return {"actor": self.actor, "critic": self.critic, "actor_target": self.actor_target,
                "critic_target": self.critic_target}

    def optimizers(self) -> dict[str, torch.optim.Optimizer]:
        return {"actor": self.actor_opt, "critic": self.critic_opt}

    def target_pairs(self) -> list[tuple[nn.Module, nn.Module]]:
        return [(self.actor, self.actor_target), (self.critic, self.critic_target)]
