"""Exceptions raised by zarm_envs. Every message names the bad value and what is allowed."""


class ZArmEnvsError(Exception):
    """Root of every error raised on purpose by zarm_envs."""


class InvalidActionError(ZArmEnvsError, ValueError):
    """An action of the wrong shape, or one holding NaN or inf."""


class InvalidOptionError(ZArmEnvsError, ValueError):
    """An unknown `reset(options=...)` key, or a value outside its allowed range."""


class SimulationUnstableError(ZArmEnvsError, RuntimeError):
    """MuJoCo raised a warning (diverging accelerations, full contact buffer, ...) during a step."""


class RenderError(ZArmEnvsError, RuntimeError):
    """Rendering was asked for in a way this machine or this env cannot do."""
