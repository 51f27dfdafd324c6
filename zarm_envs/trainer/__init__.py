"""PHER trainer: DDPG / TD3 / SAC with HER or prioritized hindsight replay (needs the `train` extra: torch).

Importing this package is cheap; torch is imported by the modules that need it (agents, loop, checkpoint).
`zarm-train` and `zarm-eval` are the command lines; `zarm_envs.trainer.loop.train(TrainConfig(...))` is the API,
and `zarm_envs.trainer.policy.load_policy(run_dir)` gives a trained policy (observation dict -> action).
"""

from zarm_envs.trainer.config import ALGOS, GOAL_STRATEGIES, REPLAYS, TrainConfig
from zarm_envs.trainer.errors import CheckpointError, ConfigError, ReplayError, TrainerError

__all__ = ["ALGOS", "GOAL_STRATEGIES", "REPLAYS", "CheckpointError", "ConfigError", "ReplayError", "TrainConfig",
           "TrainerError"]
