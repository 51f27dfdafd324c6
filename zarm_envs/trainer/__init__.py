"""PHER trainer: DDPG / TD3 / SAC with HER or prioritized hindsight replay (needs the `train` extra: torch).

Importing this package is cheap; torch is imported by the modules that need it (agents, networks, run state,
loop, policy; `checkpoint` imports it on use). `zarm-train` and `zarm-eval` are the command lines;
`zarm_envs.trainer.loop.train(TrainConfig(...))` is the API, and `zarm_envs.trainer.policy.load_policy(run_dir)`
gives a trained policy (observation dict -> action) without the training code.

Modules, from the config to the loop: `config` (TrainConfig; `config_reference` writes docs/config.md from its
field docs), `goal_env` (making and checking goal envs, reset seeds), `episode_buffer`, `hindsight` (HER
relabelling), `prioritized` and `sum_tree` (priorities), `replay` (the one object over those three), `normalizer`,
`networks`, `agents/` (DDPG, TD3, SAC, each with its own params; `agents.factory` maps the config to them),
`agent_policy` (the agent in the episode runner `zarm_envs.episode`), `run_state` (the run's objects, progress,
checkpoint payload and resume), `checkpoint` (files), `interrupt` (Ctrl-C), `run_outputs` (CSV, TensorBoard,
curve, console), `loop`, `policy` and `evaluate` (deployment and `zarm-eval`), `cli`.
"""

from zarm_envs.trainer.config import ALGOS, GOAL_STRATEGIES, REPLAYS, TrainConfig
from zarm_envs.trainer.errors import CheckpointError, ConfigError, ReplayError, TrainerError

__all__ = ["ALGOS", "GOAL_STRATEGIES", "REPLAYS", "CheckpointError", "ConfigError", "ReplayError", "TrainConfig",
           "TrainerError"]
