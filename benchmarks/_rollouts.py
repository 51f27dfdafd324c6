"""Runs inside one side's interpreter: scripted success and reset statistics, printed as JSON."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from anchor_env import make

from zarm_envs.scripted import POLICIES


def scripted_success(side: str, task: str, seeds: int) -> float:
    env, policy, wins = make(side, task), POLICIES[task], []
    for seed in range(seeds):
        obs, _ = env.reset(seed=seed)
        for _ in range(50):
            obs, _, _, _, info = env.step(policy(obs))
        wins.append(float(info["is_success"]))
    return float(np.mean(wins))


def reset_statistics(side: str, task: str, resets: int) -> dict:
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
    args = parser.parse_args()
    result = {}
    for task in POLICIES:
        result[task] = {"scripted success": scripted_success(args.side, task, args.episodes)}
        result[task].update(reset_statistics(args.side, task, args.resets))
    print("RESULT " + json.dumps(result))


if __name__ == "__main__":
    main()
