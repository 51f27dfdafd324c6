"""A run's agent as a policy for the one episode runner (`zarm_envs.episode`): exploring and test episodes."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from zarm_envs.episode import Observation, run_episode
from zarm_envs.trainer.errors import TrainerError
from zarm_envs.trainer.goal_env import TEST_STREAM, seed_for
from zarm_envs.trainer.noise import colored_gaussian
from zarm_envs.trainer.run_state import Run


class AgentPolicy:
    """Observation dict -> action of the run's agent, exploring or not, for one episode.

    Args:
        run: The run whose agent, input normalisers and generator act.
        explore: Add the agent's exploration (noise, random actions).
        noise: Standard normal draws (T, action_dim) for the episode's Gaussian noise (a coloured sequence);
            None draws white noise at every step.
    """

    def __init__(self, run: Run, explore: bool, noise: np.ndarray | None = None) -> None:
        self.run = run
        self.explore = explore
        self.noise = noise
        self.t = 0

    def __call__(self, obs: Observation) -> np.ndarray:
        run = self.run
        x = run.inputs(obs["observation"][None], obs["desired_goal"][None])
        step_noise = None if self.noise is None else self.noise[self.t:self.t + 1]
        self.t += 1
        return run.agent.act(x, self.explore, run.rng, step_noise)[0].astype(np.float32)


def collect_episode(run: Run, env: gym.Env, seed: int, explore: bool) -> tuple[dict[str, np.ndarray], float]:
    """One full episode; returns its arrays (obs, ag with T + 1 rows; g, actions with T) and final success.

    Raises:
        TrainerError: the env returned a non-finite value, or ended the episode before its horizon T.
    """
    horizon = run.spec.horizon
    coloured = explore and run.cfg.noise_beta > 0
    noise = colored_gaussian(run.cfg.noise_beta, horizon, run.spec.action_dim, run.rng) if coloured else None

    def check_finite(step: int, obs: Observation) -> None:
        """An env that returns NaN or inf (e.g. a physics blow-up) stops the run before it reaches the buffer."""
        for key in ("observation", "achieved_goal", "desired_goal"):
            if not np.all(np.isfinite(obs[key])):
                raise TrainerError(f"the env returned a non-finite {key} at step {step} of the episode reset with "
                                   f"seed {seed}: {np.asarray(obs[key]).tolist()}; nothing of this episode was stored")

    episode = run_episode(env, AgentPolicy(run, explore, noise), seed, max_steps=horizon, record=True,
                          observe=check_finite)
    if episode.steps < horizon:
        raise TrainerError(f"episode ended at step {episode.steps} of {horizon}; the trainer needs fixed-length "
                           f"episodes")
    seen: dict[str, Any] = episode.observations
    arrays = {"obs": seen["observation"], "ag": seen["achieved_goal"], "g": seen["desired_goal"][:-1],
              "actions": episode.actions}
    return arrays, episode.success


def mean_test_success(run: Run, env: gym.Env, n_episodes: int, first_seed_index: int,
                      stream: int = TEST_STREAM) -> float:
    """Mean final success of ``n_episodes`` deterministic episodes (reset seeds from the given stream)."""
    if n_episodes == 0:
        return float("nan")
    successes = [collect_episode(run, env, seed_for(run.cfg.seed, stream, first_seed_index + i), explore=False)[1]
                 for i in range(n_episodes)]
    return float(np.mean(successes))
