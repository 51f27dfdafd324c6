"""How often does the trainer's exploration move the object before any learning? One row per noise setting.

Each row builds a fresh, seeded run (untrained TD3 actor, empty normaliser) and collects exploring episodes
with the trainer's own `rollout`, exactly as the first cycles of `zarm-train` do. It reports the share of
episodes whose object ends more than 1 cm from where it started, and more than 2 cm higher. On Push the first
epochs learn only from those episodes, so the share says how much signal each noise setting collects.

    python -m benchmarks.trainer.exploration_noise                                # FetchPush, 300 episodes a row
    python -m benchmarks.trainer.exploration_noise --env ZArmPush-v0 --episodes 100
    python -m benchmarks.trainer.exploration_noise --settings 0:0.2:0.3 2:0.3:0.3 # beta:noise_eps:random_eps
"""

from __future__ import annotations

import argparse
import tempfile
import time

import numpy as np

from zarm_envs.trainer.agent_policy import collect_episode
from zarm_envs.trainer.config import TrainConfig
from zarm_envs.trainer.goal_env import TRAIN_STREAM, seed_for
from zarm_envs.trainer.run_state import build_run

DEFAULT_SETTINGS = ("0:0.2:0.3", "1:0.2:0.3", "2:0.2:0.3", "0:0.3:0.3", "2:0.3:0.3", "0:0.5:0.3", "2:0.5:0.3",
                    "0:0.2:0.5", "2:0.3:0.5")
"""beta:noise_eps:random_eps; the first is the trainer's default (white noise 0.2, 30 % random actions). Each
red-noise (beta 2) setting has its white twin at the same per-step size, so size and colour can be told apart."""


def moved_shares(env_id: str, beta: float, noise_eps: float, random_eps: float, episodes: int,
                 seed: int) -> tuple[float, float]:
    """Shares of exploring episodes that move the object > 1 cm and raise it > 2 cm (fresh run, no updates)."""
    with tempfile.TemporaryDirectory() as run_dir:
        cfg = TrainConfig(env=env_id, algo="td3", seed=seed, noise_beta=beta, noise_eps=noise_eps,
                          random_eps=random_eps, run_dir=run_dir, tensorboard=False, progress_bar=False)
        run = build_run(cfg)
        moved = raised = 0
        for i in range(episodes):
            episode, _ = collect_episode(run, run.env, seed_for(seed, TRAIN_STREAM, i), explore=True)
            start, end = episode["ag"][0], episode["ag"][-1]
            moved += np.linalg.norm(end - start) > 0.01
            raised += bool(np.max(episode["ag"][:, 2]) - start[2] > 0.02)
        run.env.close()
        run.test_env.close()
    return moved / episodes, raised / episodes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="zarm_envs/FetchPush-v0")
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--settings", nargs="+", default=list(DEFAULT_SETTINGS), metavar="BETA:NOISE:RANDOM")
    args = parser.parse_args()
    print(f"{args.env}, {args.episodes} exploring episodes per row of a fresh run (seed {args.seed}), untrained TD3")
    print(f"(binomial standard error of a share near 0.08: {np.sqrt(0.08 * 0.92 / args.episodes):.3f})")
    print("| noise_beta | noise_eps | random_eps | object moved > 1 cm | object raised > 2 cm | s |")
    print("|---|---|---|---|---|---|")
    for setting in args.settings:
        beta, noise_eps, random_eps = (float(v) for v in setting.split(":"))
        t0 = time.perf_counter()
        moved, raised = moved_shares(args.env, beta, noise_eps, random_eps, args.episodes, args.seed)
        print(f"| {beta:g} | {noise_eps:g} | {random_eps:g} | {moved:.3f} | {raised:.3f} | "
              f"{time.perf_counter() - t0:.0f} |", flush=True)


if __name__ == "__main__":
    main()
