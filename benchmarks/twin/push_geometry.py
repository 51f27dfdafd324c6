"""ZArmPush-v0 success split by the task's geometry: can the TCP get behind the cube for a straight push?

    python -m benchmarks.twin.push_geometry [--episodes 200] [--checkpoint RUN_DIR ...]

The twin clips every TCP target to its workspace box (x -0.42..-0.17, y -0.15..0.15 m), and the cube and goal
are drawn up to 0.10 m from the box centre. A straight push starts behind the cube, seen from the goal:
``cube - 0.06 m x (goal - cube) / |goal - cube|`` (half a cube plus 3.5 cm, as `zarm_envs.scripted`). Where that
point lies outside the box the arm cannot line up behind the cube; it must push at an angle or in several
strokes. This script resets the same seeds (0..N-1) for every policy and reports, per class of episode,
the final-step success of the scripted controller and of each trained checkpoint (deterministic actions).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

import gymnasium as gym
import numpy as np

import zarm_envs  # noqa: F401
from zarm_envs.envs.zarm import WORKSPACE_HIGH, WORKSPACE_LOW
from zarm_envs.scripted import policy_for

PUSH_START_OFFSET = 0.06
"""Distance of a straight push's start point behind the cube centre [m] (as `zarm_envs.scripted.push_action`)."""


def push_start_inside_box(cube_xy: np.ndarray, goal_xy: np.ndarray) -> bool:
    """True if the point behind the cube, on the line from the goal through the cube, is inside the TCP box."""
    offset = goal_xy - cube_xy
    distance = float(np.linalg.norm(offset))
    if distance < 1e-9:
        return True
    start = cube_xy - PUSH_START_OFFSET * offset / distance
    return bool(np.all(start >= WORKSPACE_LOW[:2]) and np.all(start <= WORKSPACE_HIGH[:2]))


Policy = Callable[[dict[str, np.ndarray]], np.ndarray]
"""Observation dict -> action."""


def checkpoint_policy(run_dir: str) -> tuple[Policy, str]:
    """A deterministic policy obs -> action from a zarm-train checkpoint, and its label."""
    from zarm_envs.trainer.policy import load_policy

    policy = load_policy(run_dir)
    return policy, policy.label


def episode_classes(episodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Per seed: (already within 5 cm at reset, straight-push start inside the box)."""
    env = gym.make("ZArmPush-v0")
    solved, inside = [], []
    for seed in range(episodes):
        obs, _ = env.reset(seed=seed)
        cube, goal = obs["observation"][3:5], obs["desired_goal"][:2]
        solved.append(np.linalg.norm(goal - cube) < env.unwrapped.task.distance_threshold)
        inside.append(push_start_inside_box(cube, goal))
    return np.array(solved), np.array(inside)


def final_success(policy: Policy, episodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Final-step success of ``policy`` on seeds 0..episodes-1, and per episode the cube's (distance to the
    goal at reset, closest distance during the episode, distance at the end) [m] in the table plane."""
    env = gym.make("ZArmPush-v0")
    out, distances = [], []
    for seed in range(episodes):
        obs, _ = env.reset(seed=seed)
        goal = obs["desired_goal"][:2]
        start = closest = float(np.linalg.norm(obs["achieved_goal"][:2] - goal))
        for _ in range(env.spec.max_episode_steps):
            obs, _, _, _, info = env.step(policy(obs))
            closest = min(closest, float(np.linalg.norm(obs["achieved_goal"][:2] - goal)))
        out.append(info["is_success"] > 0)
        distances.append((start, closest, float(np.linalg.norm(obs["achieved_goal"][:2] - goal))))
    return np.array(out), np.array(distances)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--checkpoint", nargs="*", default=[], help="zarm-train run folders trained on ZArmPush-v0")
    args = parser.parse_args()
    solved, inside = episode_classes(args.episodes)
    print(f"ZArmPush-v0, seeds 0..{args.episodes - 1}: {solved.mean():.1%} start within 5 cm of the goal; "
          f"the straight-push start lies inside the TCP box in {inside.sum()} episodes, outside in {(~inside).sum()}")
    print("| policy | all | push start inside box | outside box |\n|---|---|---|---|")
    policies = [(policy_for("ZArmPush-v0"), "scripted (zarm_envs.scripted)")]
    policies += [checkpoint_policy(run_dir) for run_dir in args.checkpoint]
    env = gym.make("ZArmPush-v0")
    success_m = env.unwrapped.task.distance_threshold  # the task's own success radius (5 cm)
    env.close()
    failures = []
    for policy, name in policies:
        success, distances = final_success(policy, args.episodes)
        print(f"| {name} | {success.mean():.2f} | {success[inside].mean():.2f} | {success[~inside].mean():.2f} |")
        failures.append((name, success, distances))
    print(f"\nFailed episodes: how far the goal was (median over all {args.episodes} episodes: "
          f"{np.median(failures[0][2][:, 0]):.3f} m), and whether the cube was within 5 cm of it at reset or at a step, and left again")
    print("| policy | failed | of them inside the box | goal distance at reset, median [m] | within 5 cm at some "
          "point, then left | final distance, median [m] |\n|---|---|---|---|---|---|")
    for name, success, distances in failures:
        failed = ~success
        d = distances[failed]
        if not failed.any():
            print(f"| {name} | 0 | - | - | - | - |")
            continue
        print(f"| {name} | {failed.sum()} | {(failed & inside).sum()} | {np.median(d[:, 0]):.3f} | "
              f"{(d[:, 1] < success_m).sum()} | {np.median(d[:, 2]):.3f} |")


if __name__ == "__main__":
    main()
