"""What every agent offers the training loop, and the plumbing they share."""

from __future__ import annotations

import copy
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import torch
from torch import nn

from zarm_envs.trainer.networks import Critic


@dataclass(frozen=True)
class AgentParams:
    """What every agent needs (each algorithm's params add their own fields)."""

    hidden: tuple[int, ...]
    """Hidden layer widths of every actor and critic MLP."""
    init: str
    """Initial weights of every MLP: torch or glorot (see `networks.mlp`)."""
    lr_actor: float
    """Adam learning rate of the actor."""
    lr_critic: float
    """Adam learning rate of the critic(s)."""
    gamma: float
    """Discount factor; targets are clipped to [-1/(1-gamma), 0]."""
    polyak: float
    """Target networks: theta_targ <- polyak * theta_targ + (1 - polyak) * theta."""
    random_eps: float
    """Probability of a uniform random action while exploring."""
    device: str
    """torch device of the networks."""


class Agent(ABC):
    """An off-policy actor-critic on normalised inputs ``x = [norm(observation), norm(goal)]``.

    Args:
        in_dim: Size of ``x``.
        action_dim: Size of the action.
        max_action: Bound of the (symmetric) action box.
        params: The algorithm's parameters.
    """

    def __init__(self, in_dim: int, action_dim: int, max_action: float, params: AgentParams) -> None:
        self.in_dim = in_dim
        self.action_dim = action_dim
        self.max_action = float(max_action)
        self.params = params
        self.device = torch.device(params.device)
        self.gamma = params.gamma
        self.clip_return = 1.0 / (1.0 - params.gamma)
        self.n_updates = 0

    # --- what the loop calls -------------------------------------------------------------------------
    @abstractmethod
    def act(self, x: np.ndarray, explore: bool, rng: np.random.Generator,
            noise: np.ndarray | None = None) -> np.ndarray:
        """Actions for a batch of inputs (deterministic when ``explore`` is False).

        ``noise``: standard normal draws, one per action entry, for the Gaussian exploration noise (the step's
        row of a coloured sequence); None draws fresh white noise from ``rng``."""

    @abstractmethod
    def update(self, x: torch.Tensor, action: torch.Tensor, reward: torch.Tensor, next_x: torch.Tensor,
               weight: torch.Tensor, terminal: torch.Tensor | None = None,
               discount: torch.Tensor | None = None) -> tuple[np.ndarray, dict[str, float]]:
        """One gradient step; returns |TD error| per sample (for priorities) and scalar metrics.

        ``terminal`` (1.0 = do not bootstrap) may be None: then every sample bootstraps. ``discount`` (per-row
        bootstrap discount, gamma^m for m-step returns) may be None: then it is gamma."""

    def update_targets(self) -> None:
        """Polyak-average every (online, target) pair (one fused multiply and add over all tensors)."""
        online, target = [], []
        for net, target_net in self.target_pairs():
            online.extend(net.parameters())
            target.extend(target_net.parameters())
        with torch.no_grad():
            torch._foreach_mul_(target, self.params.polyak)
            torch._foreach_add_(target, online, alpha=1.0 - self.params.polyak)

    # --- what subclasses declare --------------------------------------------------------------------
    @abstractmethod
    def modules(self) -> dict[str, nn.Module]:
        """Every network by name (online and target)."""

    @abstractmethod
    def optimizers(self) -> dict[str, torch.optim.Optimizer]:
        """Every optimiser by name."""

    @abstractmethod
    def target_pairs(self) -> list[tuple[nn.Module, nn.Module]]:
        """(online, target) network pairs."""

    # --- shared helpers --------------------------------------------------------------------------------
    def td_target(self, reward: torch.Tensor, next_value: torch.Tensor, terminal: torch.Tensor | None,
                  discount: torch.Tensor | None = None) -> torch.Tensor:
        """y = clip(r + d (1 - terminal) V'), with V' the bootstrap state's target value and d = ``discount``
        (gamma when None)."""
        d = self.gamma if discount is None else discount
        if terminal is None:
            return self.clip_target(reward + d * next_value)
        return self.clip_target(reward + d * (1.0 - terminal) * next_value)

    def clip_target(self, y: torch.Tensor) -> torch.Tensor:
        """Clip a TD target to the possible returns of a -1/0 reward: [-1/(1-gamma), 0]."""
        return y.clamp(-self.clip_return, 0.0)

    def tensor(self, x: np.ndarray) -> torch.Tensor:
        """float32 tensor on the agent's device."""
        return torch.as_tensor(x, dtype=torch.float32, device=self.device)

    def gaussian_exploration(self, action: np.ndarray, noise_eps: float, rng: np.random.Generator,
                             noise: np.ndarray | None = None) -> np.ndarray:
        """Gaussian noise of standard deviation ``noise_eps * max_action`` (``noise``, else fresh white draws),
        clipping, then uniform random actions with probability random_eps."""
        z = rng.standard_normal(action.shape) if noise is None else np.broadcast_to(noise, action.shape)
        action = action + noise_eps * self.max_action * z
        action = np.clip(action, -self.max_action, self.max_action)
        random_actions = rng.uniform(-self.max_action, self.max_action, size=action.shape)
        use_random = rng.random(action.shape[0]) < self.params.random_eps
        return np.where(use_random[:, None], random_actions, action)

    def state_dict(self) -> dict[str, Any]:
        """Networks, optimisers and the update counter."""
        return {"modules": {k: m.state_dict() for k, m in self.modules().items()},
                "optimizers": {k: o.state_dict() for k, o in self.optimizers().items()},
                "n_updates": self.n_updates, "extra": self.extra_state()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore from ``state_dict()``."""
        for k, m in self.modules().items():
            m.load_state_dict(state["modules"][k])
        for k, o in self.optimizers().items():
            o.load_state_dict(state["optimizers"][k])
        self.n_updates = int(state["n_updates"])
        self.load_extra_state(state.get("extra", {}))

    def extra_state(self) -> dict[str, Any]:
        """Anything else to checkpoint (e.g. SAC's log alpha)."""
        return {}

    def load_extra_state(self, state: dict[str, Any]) -> None:
        """Restore ``extra_state()``."""


def adam(params, lr: float) -> torch.optim.Optimizer:
    """Adam with the fused kernel (several times faster than the default per-tensor loop on CPU)."""
    return torch.optim.Adam(params, lr=lr, fused=True)


class TwinCritics(NamedTuple):
    """Two critics, their targets and one Adam over both (clipped double Q: TD3, SAC)."""

    critic1: Critic
    critic2: Critic
    critic1_target: Critic
    critic2_target: Critic
    optimizer: torch.optim.Optimizer


def twin_critics(in_dim: int, action_dim: int, max_action: float, params: AgentParams,
                 device: torch.device) -> TwinCritics:
    """Build `TwinCritics` (critic1's weights are drawn first, then critic2's)."""
    critic1 = Critic(in_dim, action_dim, params.hidden, max_action, params.init).to(device)
    critic2 = Critic(in_dim, action_dim, params.hidden, max_action, params.init).to(device)
    optimizer = adam(list(critic1.parameters()) + list(critic2.parameters()), lr=params.lr_critic)
    return TwinCritics(critic1, critic2, copy.deepcopy(critic1), copy.deepcopy(critic2), optimizer)


def frozen(module: nn.Module):
    """Context manager: no parameter gradients for ``module`` (the actor loss backpropagates through it)."""
    return _Frozen(module)


class _Frozen:
    def __init__(self, module: nn.Module) -> None:
        self.params = list(module.parameters())

    def __enter__(self) -> None:
        for p in self.params:
            p.requires_grad_(False)

    def __exit__(self, *exc: object) -> None:
        for p in self.params:
            p.requires_grad_(True)
