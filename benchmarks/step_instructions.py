"""Seeded env-step loop to count instructions with callgrind: deterministic, unlike wall-clock timings.

    valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*functools_reduce*' \
        python benchmarks/step_instructions.py ZArmPush-v0 300
    callgrind_annotate --inclusive=yes callgrind.out.<pid> | grep mj_step     # physics share

The loop runs inside `functools.reduce`, a C function, so `--toggle-collect` counts exactly the steps
(after 20 warm-up steps) and nothing of the imports or the model compilation. Two versions of the code
compared this way differ only where their instructions differ; `mj_step`'s count tells whether the
physics (and so the trajectory) changed.
"""

from __future__ import annotations

import functools
import os
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import zarm_envs  # noqa: F401


def main() -> None:
    env_id, steps = sys.argv[1], int(sys.argv[2])
    env = gym.make(env_id)
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, size=(steps, 4)).astype(np.float32)

    def step(_, action):
        _obs, _reward, terminated, truncated, _info = env.step(action)
        if terminated or truncated:
            env.reset()

    for action in actions[:20]:  # warm-up: lazily built objects, first-call paths
        step(None, action)
    functools.reduce(step, actions, None)


if __name__ == "__main__":
    main()
