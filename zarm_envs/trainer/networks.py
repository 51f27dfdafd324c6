"""MLPs for actors and critics (3 x 256 ReLU by default; the input is normalised [observation, goal])."""

from __future__ import annotations

import math

import torch
from torch import nn

from zarm_envs.trainer.config import INITS


class MLP(nn.Sequential):
    """Linear-ReLU stack ending in a linear layer whose product always runs in fp32.

    Under ``torch.autocast`` (``precision="bf16"``) the hidden layers run in bfloat16 and the output layer
    gets their activations cast back to fp32: a Q value near -20 in bfloat16 would be off by up to 0.06,
    as large as many TD errors. Outside autocast this is a plain ``nn.Sequential`` (same parameter names).
    """

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        *hidden, head = self
        for layer in hidden:
            x = layer(x)
        if x.dtype == torch.float32:
            return head(x)
        with torch.autocast(x.device.type, enabled=False):
            return head(x.float())


def mlp(in_dim: int, out_dim: int, hidden: tuple[int, ...], init: str = "torch") -> MLP:
    """Linear-ReLU stack ending in a linear layer.

    ``init`` is "torch" (``nn.Linear``'s own: weights and biases uniform in +-1/sqrt(fan_in)) or "glorot"
    (Glorot-uniform weights, zero biases: what OpenAI baselines' HER and TF1's dense layers use).

    The ReLUs work in place on the linear layer's fresh output (which its backward does not need): the same
    values and gradients with one 256 x 256 buffer fewer per layer and pass, which at batch 256 is a few
    percent of an update.
    """
    if init not in INITS:
        raise ValueError(f"unknown init {init!r}; choose one of {', '.join(INITS)}")
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(in_dim, width), nn.ReLU(inplace=True)]
        in_dim = width
    layers.append(nn.Linear(in_dim, out_dim))
    if init == "glorot":
        for layer in layers:
            if isinstance(layer, nn.Linear):
                nn.init.xavier_uniform_(layer.weight)
                nn.init.zeros_(layer.bias)
    return MLP(*layers)


class DeterministicActor(nn.Module):
    """a = max_action * tanh(MLP(x))."""

    def __init__(self, in_dim: int, action_dim: int, hidden: tuple[int, ...], max_action: float,
                 init: str = "torch") -> None:
        super().__init__()
        self.net = mlp(in_dim, action_dim, hidden, init)
        self.max_action = float(max_action)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.max_action * torch.tanh(self.net(x))

    def deterministic_action(self, x: torch.Tensor) -> torch.Tensor:
        """The action without exploration (the same as ``forward``)."""
        return self.forward(x)


class Critic(nn.Module):
    """Q(x, a / max_action)."""

    def __init__(self, in_dim: int, action_dim: int, hidden: tuple[int, ...], max_action: float,
                 init: str = "torch") -> None:
        super().__init__()
        self.net = mlp(in_dim + action_dim, 1, hidden, init)
        self.max_action = float(max_action)

    def forward(self, x: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.net(torch.cat([x, action / self.max_action], dim=-1)).squeeze(-1)


LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0


class GaussianActor(nn.Module):
    """Tanh-squashed Gaussian policy: returns an action and its log-probability (with the tanh correction)."""

    def __init__(self, in_dim: int, action_dim: int, hidden: tuple[int, ...], max_action: float,
                 init: str = "torch") -> None:
        super().__init__()
        self.net = mlp(in_dim, 2 * action_dim, hidden, init)
        self.max_action = float(max_action)
        self.log_scale = action_dim * math.log(self.max_action)  # log |d a / d tanh(u)|, 0 for max_action = 1

    def forward(self, x: torch.Tensor, deterministic: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
        mean, log_std = self.net(x).chunk(2, dim=-1)
        if deterministic:
            return self.max_action * torch.tanh(mean), torch.zeros(x.shape[0], device=x.device)
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (torch.tanh(log_std) + 1)
        std = log_std.exp()
        u = mean + std * torch.randn_like(mean)
        # log N(u; mean, std) - sum log(1 - tanh(u)^2), the latter in a numerically stable form.
        log_prob = (-0.5 * ((u - mean) / std) ** 2 - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        log_prob = log_prob - (2 * (math.log(2) - u - nn.functional.softplus(-2 * u))).sum(-1)
        if self.log_scale:  # the density of max_action * tanh(u)
            log_prob = log_prob - self.log_scale
        return self.max_action * torch.tanh(u), log_prob

    def deterministic_action(self, x: torch.Tensor) -> torch.Tensor:
        """The squashed mean: the action without exploration."""
        return self.forward(x, deterministic=True)[0]
