"""Grasp statistics for the equivalence benchmark: does a lifted cube stay in the closed gripper as it moves?

Once a policy has grasped the cube, HER exploration shakes it (Gaussian noise, 30 % uniform random actions).
If the cube slipped out more easily on one side, PickAndPlace would be harder to learn there. For each seed,
the scripted controller grasps the cube and lifts it by 8 cm; then the gripper, commanded shut, makes one of
four 15-step motions, and the cube counts as held if it is still within 3 cm of the grip point and 2 cm
above its rest height.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from benchmarks.anchor.anchor_env import make
from zarm_envs.scripted import pick_and_place_action

LIFT = 0.08  # the scripted grasp carries the cube to this height above its rest position
AMPLITUDE = 0.075  # commanded out-and-back distance (the action moves the mocap target 5 cm per unit)
HELD_CM = 3.0  # cube centre within this distance of the grip point at the end: still held
MOTIONS = ("speed 0.2", "speed 0.5", "speed 1.0", "uniform random")


def lift(env: gym.Env, seed: int) -> tuple[dict, np.ndarray] | None:
    """Reset with ``seed`` and grasp and lift the cube with the scripted controller; None if it fails in 35 steps."""
    obs, _ = env.reset(seed=seed)
    rest = obs["observation"][3:6].copy()
    target = rest + np.array([0.0, 0.0, LIFT])
    for _ in range(35):
        o = obs["observation"]
        if o[5] > rest[2] + LIFT - 0.01 and np.linalg.norm(o[3:6] - o[0:3]) < 0.02:
            return obs, rest
        obs, *_ = env.step(pick_and_place_action({**obs, "desired_goal": target}))
    return None


def motion_actions(motion: str, rng: np.random.Generator) -> np.ndarray:
    """15 actions, the gripper command -1 (close): out and back along a random upward direction, or uniform random."""
    actions = np.full((15, 4), -1.0, dtype=np.float32)
    if motion == "uniform random":
        actions[:, :3] = rng.uniform(-1.0, 1.0, (15, 3))
        return actions
    speed = float(motion.split()[1])
    direction = rng.normal(size=3)
    direction[2] = abs(direction[2])  # never down into the table
    direction /= np.linalg.norm(direction)
    steps = max(1, round(AMPLITUDE / (0.05 * speed)))  # steps each way
    sign = np.tile(np.r_[np.ones(steps), -np.ones(steps)], 15)[:15]  # out and back, repeated
    actions[:, :3] = speed * sign[:, None] * direction
    return actions


def grasp_hold_statistics(side: str, episodes: int) -> dict:
    """Share of seeds 0..episodes-1 the scripted grasp lifts, and the share still held after each motion."""
    env = make(side, "pick_and_place")
    lifted, held = 0, {motion: [] for motion in MOTIONS}
    for seed in range(episodes):
        for m, motion in enumerate(MOTIONS):
            start = lift(env, seed)
            if start is None:
                break
            obs, rest = start
            for action in motion_actions(motion, np.random.default_rng([seed, m])):
                obs, *_ = env.step(action)
            o = obs["observation"]
            held[motion].append(bool(np.linalg.norm(o[3:6] - o[0:3]) < HELD_CM * 1e-2 and o[5] > rest[2] + 0.02))
        else:
            lifted += 1
    stats = {"grasp: scripted lift by 8 cm": lifted / episodes}
    for motion, values in held.items():
        stats[f"grasp: held after 15 steps, {motion}"] = float(np.mean(values)) if values else float("nan")
    return stats
