"""Seeded env-step loop to count instructions with callgrind: deterministic, unlike wall-clock timings.

    valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*functools_reduce*' \
        python -m benchmarks.envs.step_instructions ZArmPush-v0 300
    callgrind_annotate --inclusive=yes callgrind.out.<pid> | grep mj_step     # physics share

The loop runs inside `functools.reduce`, a C function, so `--toggle-collect` counts exactly the steps
(after 20 warm-up steps) and nothing of the imports or the model compilation. Two versions of the code
compared this way differ only where their instructions differ; `mj_step`'s count tells whether the
physics (and so the trajectory) changed.
"""

from __future__ import annotations

import argparse
import functools
import os

import gymnasium as gym
import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")
import zarm_envs  # noqa: F401, E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("env_id", help="a registered env id, e.g. ZArmPush-v0")
    parser.add_argument("steps", type=int, help="steps counted after the 20 warm-up steps")
    args = parser.parse_args()
    env_id, steps = args.env_id, args.steps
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
