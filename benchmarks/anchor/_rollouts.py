"""Runs inside one side's interpreter: scripted success, reset and random-action statistics, printed as JSON.

    python -m benchmarks.anchor._rollouts --side ours [--tasks reach push slide pick_and_place] [--episodes 100]

A task without a scripted controller in `zarm_envs.scripted.POLICIES` gets the reset and random-action
statistics only.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from benchmarks.anchor._grasp_hold import grasp_hold_statistics
from benchmarks.anchor.anchor_env import TASKS, make
from zarm_envs.scripted import POLICIES


def scripted_statistics(side: str, task: str, seeds: int) -> dict:
    """Success at the last step, and the first step with success, of the scripted controller."""
    env, policy, wins, first = make(side, task), POLICIES[task], [], []
    for seed in range(seeds):
        obs, _ = env.reset(seed=seed)
        hit = None
        for t in range(50):
            obs, _, _, _, info = env.step(policy(obs))
            if hit is None and info["is_success"]:
                hit = t + 1
        wins.append(float(info["is_success"]))
        if hit is not None:
            first.append(hit)
    return {"scripted success": float(np.mean(wins)),
            "scripted first success step, median": float(np.median(first)) if first else float("nan")}


def random_action_statistics(side: str, task: str, episodes: int) -> tuple[dict, list[list[float]]]:
    """What uniform random actions do (the exploration HER starts from): cube moves and grip travel.

    Episode i resets with seed 10,000 + i and plays actions drawn from numpy's default_rng(i), so both
    sides see the same starts and the same open-loop actions. Also returns each episode's final grip
    position, for a paired comparison.
    """
    env, moved, displacement, travel, grip_end = make(side, task), [], [], [], []
    max_tilt, max_gap, fell, finger_speed = [], [], [], []
    for episode in range(episodes):
        obs, _ = env.reset(seed=10_000 + episode)
        rng = np.random.default_rng(episode)
        grip0, cube0 = obs["observation"][0:3].copy(), obs["observation"][3:6].copy()
        tilt, gap, low = 0.0, 0.0, False
        for _ in range(50):
            obs, _, _, _, _ = env.step(rng.uniform(-1.0, 1.0, 4).astype(np.float32))
            o = obs["observation"]
            fingers = o[3:5] if task == "reach" else o[9:11]  # the Fetch observation layouts
            gap = max(gap, float(fingers.sum()))
            finger_vel = o[8:10] if task == "reach" else o[23:25]  # velocity x dt [m per step]
            finger_speed.append(float(np.abs(finger_vel).mean()))
            if task != "reach":
                # Tilt of the cube's z axis from vertical: R[2,2] = cos(rx) cos(ry) for xyz Euler angles.
                tilt = max(tilt, float(np.degrees(np.arccos(np.clip(np.cos(o[11]) * np.cos(o[12]), -1, 1)))))
                low = low or bool(o[5] < cube0[2] - 0.05)
        max_tilt.append(tilt)
        max_gap.append(gap)
        fell.append(low)
        grip, cube = obs["observation"][0:3], obs["observation"][3:6]
        travel.append(np.linalg.norm(grip - grip0))
        grip_end.append(grip.tolist())
        if task != "reach":
            displacement.append(np.linalg.norm(cube - cube0))
            moved.append(displacement[-1] > 0.01)
    stats = {"random: grip travel, mean [m]": float(np.mean(travel)),
             "random: finger gap, episode max, mean [mm]": 1000 * float(np.mean(max_gap)),
             "random: finger speed x dt, mean |.| [mm/step]": 1000 * float(np.mean(finger_speed))}
    if task != "reach":
        stats["random: cube moved > 1 cm"] = float(np.mean(moved))
        stats["random: cube displacement, mean [m]"] = float(np.mean(displacement))
        stats["random: cube tilted > 10 deg"] = float(np.mean(np.array(max_tilt) > 10))
        stats["random: cube tilt, episode max, mean [deg]"] = float(np.mean(max_tilt))
        stats["random: cube fell below the table top"] = float(np.mean(fell))
    return stats, grip_end


def reset_statistics(side: str, task: str, resets: int) -> dict:
    """Start grip, goal ranges, share solved at reset and (with an object) its rest height and offsets."""
    env = make(side, task)
    grips, objects, goals, solved = [], [], [], []
    for seed in range(resets):
        obs, _ = env.reset(seed=seed)
        o = obs["observation"]
        grips.append(o[0:3])
        objects.append(o[3:6] if task != "reach" else np.full(3, np.nan))
        goals.append(obs["desired_goal"])
        solved.append(float(env.unwrapped.compute_reward(obs["achieved_goal"], obs["desired_goal"], {}) == 0))
    grips, objects, goals = map(np.array, (grips, objects, goals))
    offset = objects[:, :2] - grips[:, :2]
    stats = {
        "start grip x": grips[0, 0], "start grip y": grips[0, 1], "start grip z": grips[0, 2],
        "goal x min": goals[:, 0].min(), "goal x max": goals[:, 0].max(),
        "goal y min": goals[:, 1].min(), "goal y max": goals[:, 1].max(),
        "goal z min": goals[:, 2].min(), "goal z max": goals[:, 2].max(),
        "solved at reset": float(np.mean(solved)),
    }
    if task != "reach":
        rest = np.median(objects[:, 2])
        stats.update({
            "cube rest z": rest,
            "object offset min": offset.min(), "object offset max": offset.max(),
            "object distance min": np.linalg.norm(offset, axis=1).min(),
            "goals in the air": float(np.mean(goals[:, 2] > rest + 1e-6)),
        })
    return {k: float(v) for k, v in stats.items()}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--side", choices=["ours", "anchor"], required=True)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--resets", type=int, default=1000)
    parser.add_argument("--random-episodes", type=int, default=300)
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=TASKS)
    args = parser.parse_args()
    result = {}
    for task in args.tasks:
        result[task] = scripted_statistics(args.side, task, args.episodes) if task in POLICIES else {}
        result[task].update(reset_statistics(args.side, task, args.resets))
        random_stats, grip_end = random_action_statistics(args.side, task, args.random_episodes)
        result[task].update(random_stats)
        result[task]["_grip_end"] = grip_end
        if task == "pick_and_place":
            result[task].update(grasp_hold_statistics(args.side, args.episodes))
    print("RESULT " + json.dumps(result))


if __name__ == "__main__":
    main()
