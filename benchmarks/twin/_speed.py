"""Runs in our interpreter: steps/s of the Z-Arm envs with the time spent in IK and in physics, as JSON.

    python -m benchmarks.twin._speed [--steps 5000] [--repeats 3] [--ids ZArmPush-v0 ...]

The worker of `benchmarks.twin.speed`. Physics is every `mujoco.mj_step` call inside the env step.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import gymnasium as gym
import mink
import numpy as np

import zarm_envs  # noqa: F401
from benchmarks.anchor._speed import time_physics


def iteration_cost(controller, seeds: list[tuple[np.ndarray, np.ndarray, np.ndarray]], calls: int = 20) -> dict:
    """Time of one IK iteration [us]: mink.solve_ik vs the controller's own assembly of the same QP."""
    totals = {"mink_solve_ik_us": 0.0, "ours_us": 0.0}
    configuration, dt = controller.configuration, controller.control_dt
    limits = controller.limits_for("iteration")
    for q_seed, target, quat in seeds:
        qpos = configuration.q.copy()
        qpos[controller._qadr] = q_seed
        configuration.update(qpos)
        controller.frame_task.set_target(mink.SE3.from_rotation_and_translation(mink.SO3(quat), target))
        for name in ("mink_solve_ik_us", "ours_us"):
            t0 = time.perf_counter()
            for _ in range(calls):
                if name == "ours_us":
                    controller.qp.displacement(configuration, "iteration", controller.collision_limit)
                else:
                    mink.solve_ik(configuration, controller.tasks, dt, "daqp", damping=controller.settings.damping,
                                  limits=limits)
            totals[name] += time.perf_counter() - t0
    return {k: 1e6 * v / (calls * len(seeds)) for k, v in totals.items()}


def measure(env_id: str, steps: int, repeats: int, physics: list[float]) -> dict:
    """Steps/s, IK and physics shares (physics[0], advanced by `time_physics`), IK iterations and residuals."""
    env = gym.make(env_id)
    controller = env.unwrapped.robot.controller
    timers = {"ik": 0.0}
    solve = controller.solve

    seeds = []

    def timed_solve(*args, **kwargs):
        if len(seeds) < 200 and len(iterations) % 10 == 0:
            seeds.append((np.array(args[0]), np.array(args[1]), np.array(args[2])))
        t0 = time.perf_counter()
        result = solve(*args, **kwargs)
        timers["ik"] += time.perf_counter() - t0
        return result

    controller.solve = timed_solve
    actions = np.random.default_rng(0).uniform(-1, 1, size=(steps, 4)).astype(np.float32)
    rates, ik_share, physics_share, iterations, residuals = [], [], [], [], []
    for repeat in range(repeats):
        env.reset(seed=repeat)
        timers["ik"], physics[0] = 0.0, 0.0
        t0 = time.perf_counter()
        for action in actions:
            _, _, terminated, truncated, info = env.step(action)
            iterations.append(info["ik_iterations"])
            residuals.append(info["ik_residual"])
            if terminated or truncated:
                env.reset()
        elapsed = time.perf_counter() - t0
        rates.append(steps / elapsed)
        ik_share.append(timers["ik"] / elapsed)
        physics_share.append(physics[0] / elapsed)
    rate = statistics.median(rates)
    controller.solve = solve
    return {
        **iteration_cost(controller, seeds),
        "steps_per_s": rate,
        "ik_us_per_step": 1e6 * statistics.median(ik_share) / rate,
        "ik_share": statistics.median(ik_share),
        "physics_share": statistics.median(physics_share),
        "ik_iterations_median": float(np.median(iterations)),
        "ik_iterations_p99": float(np.percentile(iterations, 99)),
        "ik_residual_mm_median": 1e3 * float(np.median(residuals)),
        "ik_residual_mm_p99": 1e3 * float(np.percentile(residuals, 99)),
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--side", choices=["ours"], default="ours")
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--ids", nargs="+", default=["ZArmReach-v0", "ZArmPush-v0", "ZArmPickAndPlace-v0"])
    args = parser.parse_args()
    physics = [0.0]
    time_physics(physics)
    print("RESULT " + json.dumps({i: measure(i, args.steps, args.repeats, physics) for i in args.ids}))


if __name__ == "__main__":
    main()
