"""TD3 (Fujimoto et al. 2018): twin critics, target-policy smoothing, delayed actor; HER conventions."""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from torch import nn

from zarm_envs.trainer.agents.base import Agent, adam, frozen, twin_critics
from zarm_envs.trainer.agents.ddpg import DDPGParams
from zarm_envs.trainer.networks import DeterministicActor


@dataclass(frozen=True)
class TD3Params(DDPGParams):
    """TD3's parameters: DDPG's and the three of its own."""

    target_noise: float
    """Standard deviation of the target-policy smoothing noise (a fraction of the action bound)."""
    noise_clip: float
    """Clip of the target-policy smoothing noise."""
    policy_delay: int
    """One actor update every this many critic updates."""


class TD3(Agent):
    """Deterministic actor, two critics; the priority is |y - Q1| of the sample trained on."""

    params: TD3Params

    def __init__(self, in_dim: int, action_dim: int, max_action: float, params: TD3Params) -> None:
        super().__init__(in_dim, action_dim, max_action, params)
        p = params
        self.actor = DeterministicActor(in_dim, action_dim, p.hidden, max_action, p.init).to(self.device)
        self.critic1, self.critic2, self.critic1_target, self.critic2_target, self.critic_opt = twin_critics(
            in_dim, action_dim, max_action, p, self.device)
        self.actor_target = copy.deepcopy(self.actor)
        self.actor_opt = adam(self.actor.parameters(), lr=p.lr_actor)
        self._last_actor_loss = 0.0

    def act(self, x: np.ndarray, explore: bool, rng: np.random.Generator,
            noise: np.ndarray | None = None) -> np.ndarray:
        with torch.no_grad():
            action = self.actor(self.tensor(x)).cpu().numpy().astype(np.float64)
        return self.gaussian_exploration(action, self.params.noise_eps, rng, noise) if explore else action

    def update(self, x: torch.Tensor, action: torch.Tensor, reward: torch.Tensor, next_x: torch.Tensor,
               weight: torch.Tensor, terminal: torch.Tensor | None = None,
               discount: torch.Tensor | None = None) -> tuple[np.ndarray, dict[str, float]]:
        p = self.params
        # Critics: smoothed target action, y = clip(r + gamma min(Q1', Q2')), IS-weighted squared errors.
        with torch.no_grad():
            noise = (torch.randn_like(action) * p.target_noise).clamp(-p.noise_clip, p.noise_clip)
            next_action = (self.actor_target(next_x) + noise * self.max_action).clamp(-self.max_action, self.max_action)
            next_q = torch.min(self.critic1_target(next_x, next_action), self.critic2_target(next_x, next_action))
            y = self.td_target(reward, next_q, terminal, discount)
        delta1 = y - self.critic1(x, action)
        delta2 = y - self.critic2(x, action)
        critic_loss = (weight * (delta1.pow(2) + delta2.pow(2))).mean()
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()

        # Actor (unweighted), every policy_delay critic steps.
        if self.n_updates % p.policy_delay == 0:
            pi = self.actor(x)
            with frozen(self.critic1):
                actor_loss = -self.critic1(x, pi).mean() + p.action_l2 * (pi / self.max_action).pow(2).mean()
            self.actor_opt.zero_grad(set_to_none=True)
            actor_loss.backward()
            self.actor_opt.step()
            self._last_actor_loss = actor_loss.item()

        self.n_updates += 1
        td_abs = delta1.detach().abs().cpu().numpy()
        return td_abs, {"losses/qf_loss": critic_loss.item(), "losses/actor_loss": self._last_actor_loss}

    def modules(self) -> dict[str, nn.Module]:
        return {"actor": self.actor, "critic1": self.critic1, "critic2": self.critic2,
                "actor_target": self.actor_target, "critic1_target": self.critic1_target,
                "critic2_target": self.critic2_target}

    def optimizers(self) -> dict[str, torch.optim.Optimizer]:
        return {"actor": self.actor_opt, "critic": self.critic_opt}

    def target_pairs(self) -> list[tuple[nn.Module, nn.Module]]:
        return [(self.actor, self.actor_target), (self.critic1, self.critic1_target),
                (self.critic2, self.critic2_target)]

    def extra_state(self) -> dict[str, Any]:
        return {"last_actor_loss": self._last_actor_loss}

    def load_extra_state(self, state: dict[str, Any]) -> None:
        self._last_actor_loss = float(state.get("last_actor_loss", 0.0))
