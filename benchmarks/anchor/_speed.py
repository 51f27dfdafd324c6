"""Runs inside one side's interpreter: steps/s of gym.make envs under seeded random actions, as JSON.

    python -m benchmarks.anchor._speed --side ours [--steps 5000] [--repeats 3] [--tasks reach push ...]

For our envs it also times every `mujoco.mj_step` call inside the env step, to give the share of step time in
physics.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from benchmarks.anchor.anchor_env import TASKS, make


def time_physics(physics: list[float]) -> None:
    """Replace `mujoco.mj_step` in this process by a wrapper that adds each call's seconds to physics[0]."""
    import mujoco

    mj_step = mujoco.mj_step

    def timed_mj_step(*args, **kwargs) -> None:
        t0 = time.perf_counter()
        mj_step(*args, **kwargs)
        physics[0] += time.perf_counter() - t0

    mujoco.mj_step = timed_mj_step


def measure(side: str, task: str, steps: int, repeats: int, physics: list[float]) -> dict:
    """Median steps/s over `repeats` runs of `steps` seeded random actions (and, for ours, the share of the
    time in physics, read from `physics[0]`, which `time_physics` advances)."""
    env = make(side, task)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(steps, 4)).astype(np.float32)
    rates, shares = [], []
    for repeat in range(repeats):
        env.reset(seed=repeat)
        physics[0] = 0.0
        t0 = time.perf_counter()
        for action in actions:
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
        elapsed = time.perf_counter() - t0
        rates.append(steps / elapsed)
        shares.append(physics[0] / elapsed)
    result = {"steps_per_s": statistics.median(rates), "repeats": rates}
    if side == "ours":
        result["physics_share"] = statistics.median(shares)
    return result


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--side", choices=["ours", "anchor"], required=True)
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=TASKS)
    args = parser.parse_args()
    physics = [0.0]
    if args.side == "ours":
        time_physics(physics)
    result = {t: measure(args.side, t, args.steps, args.repeats, physics) for t in args.tasks}
    print("RESULT " + json.dumps(result))


if __name__ == "__main__":
    main()
