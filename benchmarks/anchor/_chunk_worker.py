"""Runs inside one side's interpreter and times chunks of env steps on request (for interleaved benchmarks).

Reads lines `ENV_ID N` on stdin, runs the next N seeded random steps of that env (resets included, the
episode stream continuing from the previous chunk) and answers `TIME seconds` on stdout. The env is made
once, on its first request. Between requests the process waits on stdin and uses no CPU, so the driver
can alternate two workers and time both sides under the same machine state.

    python -m benchmarks.anchor._chunk_worker --side ours      # then write e.g. "ZArmPush-v0 500" on stdin
"""

from __future__ import annotations

import argparse
import sys
import time

import gymnasium as gym
import numpy as np


def make(side: str, env_id: str) -> gym.Env:
    """gym.make an env id of either side (the anchor's registered from gymnasium-robotics)."""
    if side == "anchor":
        import gymnasium_robotics

        gym.register_envs(gymnasium_robotics)
    else:
        import zarm_envs  # noqa: F401
    return gym.make(env_id)


class Stream:
    """One env stepped by seeded uniform random actions, chunk after chunk."""

    def __init__(self, side: str, env_id: str) -> None:
        self.env = make(side, env_id)
        self.env.reset(seed=0)
        self.rng = np.random.default_rng(0)

    def run(self, steps: int) -> float:
        """Seconds taken by the next `steps` random steps."""
        actions = self.rng.uniform(-1, 1, size=(steps, 4)).astype(np.float32)
        env = self.env
        t0 = time.perf_counter()
        for action in actions:
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
        return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--side", choices=["ours", "anchor"], required=True)
    args = parser.parse_args()
    streams: dict[str, Stream] = {}
    for line in sys.stdin:
        env_id, steps = line.split()
        if env_id not in streams:
            streams[env_id] = Stream(args.side, env_id)
        print(f"TIME {streams[env_id].run(int(steps))!r}", flush=True)


if __name__ == "__main__":
    main()
