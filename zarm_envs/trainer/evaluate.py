"""Evaluate a checkpoint: deterministic success rate over N episodes, optionally a GIF of some of them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from zarm_envs.atomic_write import atomic_path
from zarm_envs.episode import run_episode
from zarm_envs.trainer.errors import ConfigError
from zarm_envs.trainer.goal_env import EVAL_STREAM, make_env, seed_for
from zarm_envs.trainer.policy import Policy, load_policy


def evaluate_checkpoint(path: str | Path, episodes: int = 50, seed: int = 12345, gif: str | None = None,
                        gif_episodes: int = 3, camera: str | None = None, device: str = "cpu",
                        env_kwargs: dict[str, Any] | None = None) -> tuple[float, int]:
    """Load a checkpoint and run ``episodes`` deterministic episodes.

    Args:
        path: checkpoint.pt or its run folder.
        episodes: Number of episodes (>= 1).
        seed: Seed of the evaluation resets (independent of training and test seeds).
        gif: If given, write the first ``gif_episodes`` episodes (rgb_array frames) to this GIF (needs Pillow).
        gif_episodes: Episodes in the GIF.
        camera: ``camera_name`` passed to the env for rendering.
        device: torch device.
        env_kwargs: ``gym.make`` keywords that override or extend the ones the run was trained with.

    Returns:
        (success rate, episodes).
    """
    if episodes < 1:
        raise ConfigError(f"episodes must be >= 1, got {episodes}")
    if gif and gif_episodes < 1:
        raise ConfigError(f"gif_episodes must be >= 1 to write a GIF, got {gif_episodes}")
    policy = load_policy(path, device)
    kwargs = {**policy.env_kwargs, **(env_kwargs or {})}
    env = make_env(policy.env_id, **kwargs)
    horizon = policy.spec.horizon
    successes = [run_episode(env, policy, seed_for(seed, EVAL_STREAM, i), max_steps=horizon).success
                 for i in range(episodes)]
    env.close()
    if gif:
        _write_gif(policy, kwargs, gif, gif_episodes, seed, camera)
    return float(np.mean(successes)), episodes


def _write_gif(policy: Policy, env_kwargs: dict[str, Any], path: str, n: int, seed: int,
               camera: str | None) -> None:
    """The first ``n`` evaluation episodes, every step rendered, as one GIF at ``path``."""
    try:
        from PIL import Image
    except ImportError as exc:
        raise ConfigError("--gif needs Pillow: pip install 'zarm-envs[media]'") from exc
    kwargs = {**env_kwargs, "render_mode": "rgb_array"}
    if camera:
        kwargs["camera_name"] = camera
    env = make_env(policy.env_id, **kwargs)
    every_step = range(policy.spec.horizon + 1)
    frames = [frame for i in range(n)
              for frame in run_episode(env, policy, seed_for(seed, EVAL_STREAM, i), max_steps=policy.spec.horizon,
                                       render_at=every_step).frames]
    env.close()
    images = [Image.fromarray(f) for f in frames]
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(target) as tmp:  # a crash leaves no half-written GIF
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:], duration=40, loop=0)
