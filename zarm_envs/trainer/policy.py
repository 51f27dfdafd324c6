"""A trained policy on its own: load a checkpoint's actor and normalisers, map observations to actions.

This is what a deployment needs (twin or real arm): no replay buffer, no optimiser, no training loop; only the
actor network, the input normalisers and the env's sizes.

    policy = load_policy("runs/zarm-reach")
    env = gymnasium.make(policy.env_id, **policy.env_kwargs)
    obs, _ = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(policy(obs))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from torch import nn

from zarm_envs.trainer import checkpoint
from zarm_envs.trainer.config import config_from_dict
from zarm_envs.trainer.errors import ConfigError
from zarm_envs.trainer.goal_env import EnvSpec, describe, make_env
from zarm_envs.trainer.networks import DeterministicActor, GaussianActor
from zarm_envs.trainer.normalizer import InputNormalizer

ACTORS: dict[str, type[DeterministicActor] | type[GaussianActor]] = {
    "ddpg": DeterministicActor, "td3": DeterministicActor, "sac": GaussianActor}
"""The actor network each algorithm trains (stored as ``agent/modules/actor`` in a checkpoint)."""


@dataclass
class Policy:
    """Deterministic action of a trained agent for a goal-env observation dict.

    Call it with one observation (``observation`` of shape (obs_dim,)) or a batch (shape (N, obs_dim));
    the action has the matching shape, float32, inside the env's action box.
    """

    actor: nn.Module
    """A `DeterministicActor` or `GaussianActor` (its ``deterministic_action`` is used)."""
    inputs: InputNormalizer
    spec: EnvSpec
    env_id: str
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    epoch: int = 0
    label: str = ""

    def __call__(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        if not isinstance(obs, dict) or "observation" not in obs or "desired_goal" not in obs:
            keys = sorted(obs) if isinstance(obs, dict) else type(obs).__name__
            raise ConfigError(f"the policy needs a goal-env observation dict with 'observation' and "
                              f"'desired_goal', got {keys}")
        o = self._checked("observation", obs["observation"], self.spec.obs_dim)
        g = self._checked("desired_goal", obs["desired_goal"], self.spec.goal_dim)
        if o.shape[:-1] != g.shape[:-1]:
            raise ConfigError(f"observation batch {o.shape} and desired_goal batch {g.shape} differ in length")
        single = o.ndim == 1
        x = self.inputs(np.atleast_2d(o), np.atleast_2d(g))
        device = next(self.actor.parameters()).device
        with torch.no_grad():
            action = self.actor.deterministic_action(torch.as_tensor(x, dtype=torch.float32, device=device))
        action = action.cpu().numpy().astype(np.float32)
        return action[0] if single else action

    @staticmethod
    def _checked(key: str, value: Any, dim: int) -> np.ndarray:
        array = np.asarray(value, dtype=np.float64)
        if array.ndim not in (1, 2) or array.shape[-1] != dim:
            raise ConfigError(f"{key} must have shape ({dim},) or (N, {dim}), got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ConfigError(f"{key} holds non-finite values: {array.tolist()}")
        return array


def load_policy(path: str | Path, device: str = "cpu") -> Policy:
    """The deterministic policy of a ``zarm-train`` checkpoint (the file or its run folder).

    One env of the run's id and keywords is built to check its spaces against the checkpoint, then closed.

    Raises:
        CheckpointError: no readable checkpoint at ``path``.
        ConfigError: the env cannot be built or its spaces do not match the stored networks.
    """
    if device.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(f"device {device!r} requested but torch sees no CUDA device; use --device cpu")
    payload = checkpoint.load(path)
    cfg = config_from_dict(dict(payload["config"], device=device, tensorboard=False, progress_bar=False))
    env = make_env(cfg.env, **cfg.env_kwargs)
    try:
        spec = describe(env)
    finally:
        env.close()
    actor = ACTORS[cfg.algo](spec.obs_dim + spec.goal_dim, spec.action_dim, cfg.hidden, spec.max_action, cfg.init)
    inputs = InputNormalizer(spec.obs_dim, spec.goal_dim, cfg.clip_obs, cfg.norm_eps, cfg.norm_clip)
    try:
        actor.load_state_dict(payload["agent"]["modules"]["actor"])
        actor.to(torch.device(device)).eval()
        inputs.load_state_dict(payload["inputs"])
    except (RuntimeError, ValueError) as exc:
        raise ConfigError(f"the checkpoint {str(path)!r} does not fit env {cfg.env!r} with {cfg.env_kwargs}: "
                          f"{exc}") from exc
    epoch = int(payload["progress"]["epoch"])
    return Policy(actor, inputs, spec, cfg.env, dict(cfg.env_kwargs), epoch,
                  f"{cfg.algo} {cfg.replay} s{cfg.seed}, epoch {epoch}")
