"""Errors raised by the trainer; all derive from `zarm_envs.errors.ZArmEnvsError`."""

from zarm_envs.errors import ZArmEnvsError


class TrainerError(ZArmEnvsError):
    """Root of the trainer's errors."""


class ConfigError(TrainerError, ValueError):
    """A configuration value is invalid (unknown algorithm, replay, env id, out-of-range number)."""


class ReplayError(TrainerError, ValueError):
    """Invalid use of a replay buffer or priority tree (bad index, empty buffer, bad priority)."""


class CheckpointError(TrainerError):
    """A checkpoint is missing, unreadable or incompatible with the requested run."""
