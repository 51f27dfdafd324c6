"""The one episode runner: reset with a seed, then step a policy until the episode ends.

Training (exploring and test episodes), `zarm-eval` (success rate, GIF) and `zarm-demo` (contact sheet) all
run their episodes through `run_episode`. A policy is any callable from a goal-env observation dict to an
action; the runner imports no torch, so a scripted policy and a trained one run the same way.
"""

from __future__ import annotations

from collections.abc import Callable, Container
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

Observation = dict[str, np.ndarray]
Policy = Callable[[Observation], np.ndarray]


@dataclass
class Episode:
    """What `run_episode` saw."""

    steps: int
    """Env steps taken."""
    success: float
    """``info["is_success"]`` of the last step (0.0 when the env does not report it)."""
    observations: dict[str, np.ndarray] = field(default_factory=dict)
    """With ``record=True``: each observation key stacked over time, ``steps + 1`` rows (the reset first)."""
    actions: np.ndarray | None = None
    """With ``record=True``: the actions, ``steps`` rows."""
    frames: list[np.ndarray] = field(default_factory=list)
    """``env.render()`` after the steps named in ``render_at`` (0: after the reset)."""


def run_episode(env: gym.Env, policy: Policy, seed: int | None, max_steps: int | None = None, record: bool = False,
                render_at: Container[int] = (), observe: Callable[[int, Observation], None] | None = None) -> Episode:
    """Run one episode of ``policy`` in ``env``.

    Args:
        env: A Gymnasium env with dict observations.
        policy: Maps an observation to an action.
        seed: Seed of ``env.reset``.
        max_steps: Stop after this many steps even if the env has not ended the episode (None: run until
            ``terminated`` or ``truncated``).
        record: Keep every observation and action (`Episode.observations`, `Episode.actions`).
        render_at: Steps after which to keep a frame of ``env.render()`` (0 = the reset).
        observe: Called as ``observe(step, observation)`` after the reset (step 0) and after every step,
            before the policy sees the observation; it may raise to stop the episode (e.g. on a NaN).

    Returns:
        The episode's length, final success and whatever was asked to be kept.
    """
    obs, info = env.reset(seed=seed)
    history: list[Observation] = [obs] if record else []
    actions: list[np.ndarray] = []
    frames = [env.render()] if 0 in render_at else []
    if observe is not None:
        observe(0, obs)
    t, info = 0, {}
    while max_steps is None or t < max_steps:
        action = policy(obs)
        obs, _, terminated, truncated, info = env.step(action)
        t += 1
        if observe is not None:
            observe(t, obs)
        if record:
            history.append(obs)
            actions.append(np.asarray(action))
        if t in render_at:
            frames.append(env.render())
        if terminated or truncated:
            break
    episode = Episode(steps=t, success=float(info.get("is_success", 0.0)), frames=frames)
    if record:
        episode.observations = {key: np.stack([o[key] for o in history]) for key in history[0]}
        episode.actions = np.stack(actions) if actions else np.zeros((0,))
    return episode
