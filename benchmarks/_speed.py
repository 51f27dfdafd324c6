"""Runs inside one side's interpreter: steps/s of gym.make envs under seeded random actions, as JSON.

For our envs it also times `mj_step` inside the env step, to give the share of step time in physics.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from anchor_env import make


def measure(side: str, task: str, steps: int, repeats: int) -> dict:
    env = make(side, task)
    physics = [0.0]
    if side == "ours":
        import mujoco

        inner = env.unwrapped
        model, data, nstep = inner.model, inner.data, inner.n_substeps

        def timed_physics_step() -> None:
            t0 = time.perf_counter()
            mujoco.mj_step(model, data, nstep=nstep)
            physics[0] += time.perf_counter() - t0

        inner._physics_step = timed_physics_step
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
    parser.add_argument("--tasks", nargs="+", default=["reach", "push", "pick_and_place"])
    args = parser.parse_args()
    print("RESULT " + json.dumps({t: measure(args.side, t, args.steps, args.repeats) for t in args.tasks}))


if __name__ == "__main__":
    main()
