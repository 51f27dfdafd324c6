"""Run state: every live object of a run built from its config, where the run stands, and checkpoint/resume.

A checkpoint payload holds everything needed to continue a run bit for bit: the config, the progress (with
the running sums of the epoch in progress), the agent (networks and optimisers), the input normalisers, the
replay (episodes, priorities, beta) and every random state (numpy generator, torch, CUDA, Python).
"""

from __future__ import annotations

import dataclasses
import random
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch

from zarm_envs.trainer import checkpoint
from zarm_envs.trainer.agents import Agent, make_agent
from zarm_envs.trainer.config import RESUME_OVERRIDABLE, TrainConfig, config_from_dict
from zarm_envs.trainer.episode_buffer import EpisodeBuffer
from zarm_envs.trainer.errors import ConfigError
from zarm_envs.trainer.goal_env import EnvSpec, describe, make_env, reward_fn
from zarm_envs.trainer.hindsight import HindsightRelabeller
from zarm_envs.trainer.normalizer import InputNormalizer
from zarm_envs.trainer.prioritized import make_prioritizer
from zarm_envs.trainer.replay import HindsightReplay


@dataclass
class EpochTotals:
    """Running sums of the epoch in progress (reset when it is finished)."""

    episodes: int = 0
    """Exploration episodes collected."""
    train_success: float = 0.0
    """Sum of their final successes."""
    updates: int = 0
    """Gradient steps taken."""
    losses: dict[str, float] = field(default_factory=dict)
    """Sum of each logged loss (e.g. ``losses/qf_loss``) over the updates."""
    rollout_s: float = 0.0
    """Time spent collecting episodes [s]."""
    update_s: float = 0.0
    """Time spent in gradient steps and target updates [s]."""
    start_wall_s: float | None = None
    """The run's wall clock when the epoch started [s] (None until it has)."""

    def add_losses(self, metrics: dict[str, float]) -> None:
        """Add one update's metrics to the sums."""
        for key, value in metrics.items():
            self.losses[key] = self.losses.get(key, 0.0) + value


@dataclass
class Progress:
    """Counters and history: everything about where the run stands."""

    epoch: int = 0
    """Completed epochs."""
    cycle: int = 0
    """Completed cycles inside the current epoch."""
    env_steps: int = 0
    updates: int = 0
    episodes: int = 0
    wall_s: float = 0.0
    """Training wall clock so far, summed over sessions [s]."""
    history: list[dict[str, Any]] = field(default_factory=list)
    """One row per completed epoch (what progress.csv holds)."""
    epoch_totals: EpochTotals = field(default_factory=EpochTotals)

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> Progress:
        """The inverse of ``dataclasses.asdict``."""
        return cls(**{**values, "epoch_totals": EpochTotals(**values["epoch_totals"])})


@dataclass
class Run:
    """Every live object of a run, built from a config by `build_run`."""

    cfg: TrainConfig
    env: gym.Env
    """The exploration env."""
    test_env: gym.Env
    """The env of the deterministic test episodes."""
    spec: EnvSpec
    agent: Agent
    replay: HindsightReplay
    inputs: InputNormalizer
    rng: np.random.Generator
    """The run's one numpy generator: exploration noise, relabelling and priority sampling."""
    progress: Progress


def build_run(cfg: TrainConfig) -> Run:
    """Seed everything and construct the envs, agent, replay and input normalisers from ``cfg``."""
    cfg.validate()
    if cfg.device.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(f"device {cfg.device!r} requested but torch sees no CUDA device; use --device cpu")
    torch.set_num_threads(cfg.torch_threads)
    random.seed(cfg.seed)
    np.random.seed(cfg.seed % 2**32)
    torch.manual_seed(cfg.seed)
    env, test_env = make_env(cfg.env, **cfg.env_kwargs), make_env(cfg.env, **cfg.env_kwargs)
    spec = describe(env)
    episodes = EpisodeBuffer(cfg.buffer_size, spec.horizon, spec.obs_dim, spec.goal_dim, spec.action_dim)
    relabeller = HindsightRelabeller(episodes, reward_fn(env), cfg.her_strategy, cfg.her_k, cfg.her_next_goal_terminal,
                                     cfg.n_step, cfg.gamma)
    prioritizer = make_prioritizer(cfg.replay, episodes.capacity, cfg.resolved_alpha(), cfg.priority_eps,
                                   cfg.rank_sort_every)
    agent = make_agent(spec.obs_dim + spec.goal_dim, spec.action_dim, spec.max_action, cfg)
    inputs = InputNormalizer(spec.obs_dim, spec.goal_dim, cfg.clip_obs, cfg.norm_eps, cfg.norm_clip)
    return Run(cfg, env, test_env, spec, agent, HindsightReplay(episodes, relabeller, prioritizer), inputs,
               np.random.default_rng(cfg.seed), Progress())


def checkpoint_payload(run: Run) -> dict[str, Any]:
    """Everything needed to continue the run bit for bit."""
    return {
        "config": dataclasses.asdict(run.cfg),
        "progress": dataclasses.asdict(run.progress),
        "agent": run.agent.state_dict(),
        "inputs": run.inputs.state_dict(),
        "replay": run.replay.state_dict(),
        "rng": run.rng.bit_generator.state,
        "torch_rng": torch.get_rng_state(),
        "cuda_rng": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None,
        "python_rng": random.getstate(),
    }


def restore(run: Run, payload: dict[str, Any]) -> None:
    """Load a checkpoint payload into a freshly built run."""
    run.progress = Progress.from_dict(payload["progress"])
    run.agent.load_state_dict(payload["agent"])
    run.inputs.load_state_dict(payload["inputs"])
    run.replay.load_state_dict(payload["replay"])
    run.rng.bit_generator.state = payload["rng"]
    torch.set_rng_state(payload["torch_rng"])
    if payload.get("cuda_rng") is not None and torch.cuda.is_available():
        torch.cuda.set_rng_state_all(payload["cuda_rng"])
    random.setstate(payload["python_rng"])


def config_for_resume(path: str | Path, overrides: dict[str, Any] | None = None) -> tuple[TrainConfig, dict[str, Any]]:
    """The stored config of a checkpoint with the allowed overrides applied, and the payload.

    The resumed run writes into the folder that holds the checkpoint (not the folder stored in it, which is
    stale once a run folder is moved or copied), unless ``run_dir`` is given as an override.
    """
    payload = checkpoint.load(path)
    values = dict(payload["config"])
    values["run_dir"] = str(checkpoint.resolve(path).parent)
    for key, value in (overrides or {}).items():
        if key not in RESUME_OVERRIDABLE and value != values.get(key):
            raise ConfigError(f"--{key.replace('_', '-')} cannot change on resume (stored {values.get(key)!r}, "
                              f"given {value!r}); only {', '.join(RESUME_OVERRIDABLE)} can")
        values[key] = value
    return config_from_dict(values), payload
