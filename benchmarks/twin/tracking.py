"""Z-Arm twin figures quoted in docs/twin.md: scripted success, 5 cm step tracking, joint-speed demand.

    python -m benchmarks.twin.tracking [--episodes 100] [--steps 200]

- scripted success of `zarm_envs.scripted` over seeded episodes of each ZArm task;
- 5 cm Cartesian steps from rest at random in-workspace points: IK error, TCP error after one control step
  and after a second one that holds the joint command (the physics advanced with the servo set-points fixed);
- uniformly random actions: share of steps whose joint motion exceeds the rated joint speeds over 40 ms
  (`info["joint_speed_ratio"]`), in the default and in the `real_time` mode.
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import mujoco
import numpy as np

import zarm_envs  # noqa: F401
from zarm_envs.envs.zarm import WORKSPACE_HIGH, WORKSPACE_LOW
from zarm_envs.robots.zarm_s622 import HOME
from zarm_envs.scripted import policy_for


def scripted_success(env_id: str, episodes: int) -> float:
    """Share of seeds 0..episodes-1 on which the scripted controller succeeds at the last step."""
    env, policy, successes = gym.make(env_id), policy_for(env_id), 0.0
    for seed in range(episodes):
        obs, _ = env.reset(seed=seed)
        for _ in range(50):
            obs, _, _, _, info = env.step(policy(obs))
        successes += info["is_success"]
    return successes / episodes


def step_tracking(n: int, env_id: str = "ZArmReach-v0") -> dict[str, np.ndarray]:
    """IK error and TCP error [mm] after one and two control steps, for ``n`` random 5 cm steps from rest."""
    env = gym.make(env_id).unwrapped
    env.reset(seed=0)
    robot, data = env.robot, env.data
    rng = np.random.default_rng(0)
    low, high = np.array(WORKSPACE_LOW), np.array(WORKSPACE_HIGH)
    out = {"ik": [], "one_step": [], "two_steps": []}
    while len(out["ik"]) < n:
        start, direction = rng.uniform(low, high), rng.normal(size=3)
        target = start + 0.05 * direction / np.linalg.norm(direction)
        if np.any(target < low) or np.any(target > high):
            continue
        q = robot.controller.solve(HOME, start, robot.tcp_quat, max_iterations=200, speed_limit="none",
                                   tolerance=1e-6).q
        data.qpos[robot._arm_qpos], data.qvel[:] = q, 0.0
        data.ctrl[robot._arm_act], data.ctrl[robot._arm_vel_act] = q, 0.0
        robot.reset(env.model, data)  # the next step's joint ramp starts from the commanded q
        mujoco.mj_forward(env.model, data)
        obs, _, _, _, info = env.step(np.r_[(target - start) / 0.05, 0.0])
        out["ik"].append(info["ik_residual"])
        out["one_step"].append(np.linalg.norm(obs["observation"][:3] - target))
        # A second control step that holds the command: after a step the servos hold its last set-point
        # (the target, at zero feed-forward velocity), so this is the physics alone.
        mujoco.mj_step(env.model, data, nstep=env.n_substeps)
        out["two_steps"].append(np.linalg.norm(data.site_xpos[robot._tcp_site] - target))
    return {k: 1e3 * np.array(v) for k, v in out.items()}


def speed_demand(real_time: bool, steps: int = 3000) -> tuple[float, float, float]:
    """Under seeded uniform random actions: share of steps [%] above the rated joint speeds, the largest
    ratio, and the median IK residual [mm]."""
    env = gym.make("ZArmPush-v0", real_time=real_time)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    ratios, residuals = [], []
    for i in range(steps):
        *_, info = env.step(rng.uniform(-1, 1, 4))
        ratios.append(info["joint_speed_ratio"])
        residuals.append(info["ik_residual"])
        if (i + 1) % 50 == 0:
            env.reset()
    ratios = np.array(ratios)
    return 100 * float(np.mean(ratios > 1 + 1e-6)), float(ratios.max()), 1e3 * float(np.median(residuals))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--steps", type=int, default=200)
    args = parser.parse_args()
    print(f"| task | scripted success over {args.episodes} seeds |\n|---|---|")
    for env_id in ("ZArmReach-v0", "ZArmPush-v0", "ZArmPickAndPlace-v0"):
        print(f"| {env_id} | {100 * scripted_success(env_id, args.episodes):.0f} % |")
    t = step_tracking(args.steps)
    print(f"\n{args.steps} random 5 cm steps from rest [mm]: median / p95 / max")
    for key, label in (("ik", "IK error"), ("one_step", "TCP after one step"), ("two_steps", "TCP after two steps")):
        v = t[key]
        print(f"  {label:20s} {np.median(v):.2f} / {np.percentile(v, 95):.2f} / {v.max():.2f}")
    for real_time in (False, True):
        share, worst, residual = speed_demand(real_time)
        print(f"\nrandom actions, real_time={real_time}: {share:.1f} % of steps above the rated joint speeds "
              f"(worst {worst:.2f}x); IK residual median {residual:.2f} mm")


if __name__ == "__main__":
    main()
