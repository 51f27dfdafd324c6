"""SAC (Haarnoja et al. 2018) with a fixed entropy coefficient by default (tuned: alpha <= 0)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from torch import nn

from zarm_envs.trainer.agents.base import Agent, AgentParams, adam, frozen, twin_critics
from zarm_envs.trainer.networks import GaussianActor


@dataclass(frozen=True)
class SACParams(AgentParams):
    """SAC's parameters."""

    alpha: float
    """Entropy coefficient; a value <= 0 means tuned automatically towards entropy -dim(A)."""


class SAC(Agent):
    """Squashed-Gaussian actor, two critics with targets; the target includes the entropy term.

    Automatic entropy tuning often fails on Fetch tasks (see the reference), hence the fixed default.
    """

    params: SACParams

    def __init__(self, in_dim: int, action_dim: int, max_action: float, params: SACParams) -> None:
        super().__init__(in_dim, action_dim, max_action, params)
        p = params
        self.actor = GaussianActor(in_dim, action_dim, p.hidden, max_action, p.init).to(self.device)
        self.critic1, self.critic2, self.critic1_target, self.critic2_target, self.critic_opt = twin_critics(
            in_dim, action_dim, max_action, p, self.device)
        self.actor_opt = adam(self.actor.parameters(), lr=p.lr_actor)
        self.tune_alpha = p.alpha <= 0
        self.target_entropy = -float(action_dim)
        start = 0.02 if self.tune_alpha else p.alpha
        self.log_alpha = torch.tensor(math.log(start), device=self.device, requires_grad=self.tune_alpha)
        self.alpha_opt = adam([self.log_alpha], lr=p.lr_actor) if self.tune_alpha else None

    @property
    def alpha(self) -> float:
        """Current entropy coefficient."""
        return float(self.log_alpha.exp())

    def act(self, x: np.ndarray, explore: bool, rng: np.random.Generator,
            noise: np.ndarray | None = None) -> np.ndarray:
        # ``noise`` is unused: SAC explores by sampling its own policy (the config refuses noise_beta for it).
        with torch.no_grad():
            action, _ = self.actor(self.tensor(x), deterministic=not explore)
        action = action.cpu().numpy().astype(np.float64)
        if explore and self.params.random_eps > 0:
            use_random = rng.random(action.shape[0]) < self.params.random_eps
            random_actions = rng.uniform(-self.max_action, self.max_action, size=action.shape)
            action = np.where(use_random[:, None], random_actions, action)
        return action

    def update(self, x: torch.Tensor, action: torch.Tensor, reward: torch.Tensor, next_x: torch.Tensor,
               weight: torch.Tensor, terminal: torch.Tensor | None = None,
               discount: torch.Tensor | None = None) -> tuple[np.ndarray, dict[str, float]]:
        alpha = self.log_alpha.detach().exp()
        # Critics: y = clip(r + gamma (min Q'(x', a') - alpha log pi(a'|x'))), a' ~ pi(.|x').
        with torch.no_grad():
            next_action, next_logp = self.actor(next_x)
            next_q = torch.min(self.critic1_target(next_x, next_action), self.critic2_target(next_x, next_action))
            y = self.td_target(reward, next_q - alpha * next_logp, terminal, discount)
        delta1 = y - self.critic1(x, action)
        delta2 = y - self.critic2(x, action)
        critic_loss = (weight * (delta1.pow(2) + delta2.pow(2))).mean()
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()

        # Actor (unweighted): minimise alpha log pi - min Q.
        pi, logp = self.actor(x)
        with frozen(self.critic1), frozen(self.critic2):
            q_pi = torch.min(self.critic1(x, pi), self.critic2(x, pi))
        actor_loss = (alpha * logp - q_pi).mean()
        self.actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward()
        self.actor_opt.step()

        if self.alpha_opt is not None:
            alpha_loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
            self.alpha_opt.zero_grad(set_to_none=True)
            alpha_loss.backward()
            self.alpha_opt.step()

        self.n_updates += 1
        td_abs = delta1.detach().abs().cpu().numpy()
        return td_abs, {"losses/qf_loss": critic_loss.item(), "losses/actor_loss": actor_loss.item(),
                        "losses/alpha": float(alpha)}

    def modules(self) -> dict[str, nn.Module]:
        return {"actor": self.actor, "critic1": self.critic1, "critic2": self.critic2,
                "critic1_target": self.critic1_target, "critic2_target": self.critic2_target}

    def optimizers(self) -> dict[str, torch.optim.Optimizer]:
        opts = {"actor": self.actor_opt, "critic": self.critic_opt}
        if self.alpha_opt is not None:
            opts["alpha"] = self.alpha_opt
        return opts

    def target_pairs(self) -> list[tuple[nn.Module, nn.Module]]:
        return [(self.critic1, self.critic1_target), (self.critic2, self.critic2_target)]

    def extra_state(self) -> dict[str, Any]:
        return {"log_alpha": self.log_alpha.detach().cpu().clone()}

    def load_extra_state(self, state: dict[str, Any]) -> None:
        if "log_alpha" in state:
            with torch.no_grad():
                self.log_alpha.copy_(state["log_alpha"])
