"""Wall clock: seconds per epoch of zarm-train, and throughput against stable-baselines3 + HerReplayBuffer.

Both sides: the same env, 3 x 256 MLPs, batch 256, one gradient step per env step (2,500 env steps and about
2,500 updates), HER 'future' with k = 4, CPU, one torch thread (`--threads N`: N on both sides). SB3 runs in its own virtual environment
(never installed into the project's): create it once with

    python3 -m venv /tmp/sb3-venv && /tmp/sb3-venv/bin/pip install "torch==2.13.0" stable-baselines3 \\
        "gymnasium==1.4.0" "mujoco==4.0.1" dm-control

    python -m benchmarks.trainer.speed --sb3-python /tmp/sb3-venv/bin/python --env zarm_envs/FetchPush-v0
    python -m benchmarks.trainer.speed --skip-sb3        # only our seconds per default epoch
    python -m benchmarks.trainer.speed --precisions fp32 bf16   # ours in both precisions, then SB3 (fp32)

SB3 always runs in fp32; our bf16 rows use `--precision bf16` (bfloat16 hidden-layer products under autocast).

Also reported: our default epoch (50 episodes, 2,000 updates, 10 test episodes) per algorithm.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
"""The repository root: on the SB3 process's PYTHONPATH, so that it imports this checkout's zarm_envs."""
os.environ.setdefault("MUJOCO_GL", "egl")

SB3_SCRIPT = r"""
import json, sys, time
import torch
torch.set_num_threads(int(sys.argv[4]))
import gymnasium as gym
import zarm_envs
from stable_baselines3 import SAC, TD3, HerReplayBuffer
from stable_baselines3.common.noise import NormalActionNoise
import numpy as np
algo, env_id, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
env = gym.make(env_id)
kwargs = dict(replay_buffer_class=HerReplayBuffer,
              replay_buffer_kwargs=dict(n_sampled_goal=4, goal_selection_strategy="future"),
              policy_kwargs=dict(net_arch=[256, 256, 256]), batch_size=256, gamma=0.98, learning_rate=1e-3,
              buffer_size=1_000_000, train_freq=1, gradient_steps=1, learning_starts=50, seed=0, verbose=0,
              device="cpu")
if algo == "td3":
    model = TD3("MultiInputPolicy", env, action_noise=NormalActionNoise(np.zeros(4), 0.2 * np.ones(4)), **kwargs)
else:
    model = SAC("MultiInputPolicy", env, **kwargs)
t0 = time.perf_counter()
model.learn(total_timesteps=steps)
wall = time.perf_counter() - t0
print(json.dumps({"wall_s": wall, "env_steps": steps, "updates": steps - 50}))
"""


def ours(algo: str, env_id: str, updates_per_cycle: int, n_test: int, run_dir: str, precision: str = "fp32",
         threads: int = 1) -> dict:
    """One epoch of zarm-train (HER replay, seed 0): its wall, rollout and update seconds, steps and updates."""
    from zarm_envs.trainer import TrainConfig
    from zarm_envs.trainer.loop import train

    cfg = TrainConfig(env=env_id, algo=algo, replay="her", seed=0, epochs=1, updates_per_cycle=updates_per_cycle,
                      n_test_episodes=n_test, run_dir=run_dir, tensorboard=False, progress_bar=False,
                      torch_threads=threads, precision=precision)
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        row = train(cfg).history[-1]
    return {"wall_s": time.perf_counter() - t0, "epoch_s": row["epoch_s"], "env_steps": row["env_steps"],
            "updates": row["updates"], "rollout_s": row["rollout_s"], "update_s": row["update_s"]}


def sb3(python: str, algo: str, env_id: str, steps: int, threads: int = 1) -> dict:
    """SB3's algo + HerReplayBuffer for `steps` env steps in the interpreter `python`: wall seconds, steps, updates."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": str(threads)}
    out = subprocess.run([python, "-c", SB3_SCRIPT, algo, env_id, str(steps), str(threads)], env=env, capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def cpu_model() -> str:
    """The CPU's model name (machines differ by 2x and more: report it with every timing)."""
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return "unknown"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="zarm_envs/FetchPush-v0")
    parser.add_argument("--algos", nargs="+", default=["td3", "sac"])
    parser.add_argument("--sb3-python", default="/tmp/sb3-venv/bin/python")
    parser.add_argument("--skip-sb3", action="store_true")
    parser.add_argument("--default-epochs", action="store_true", help="also time our default epoch (40 updates/cycle)")
    parser.add_argument("--precisions", nargs="+", default=["fp32"], choices=["fp32", "bf16"],
                        help="our update precisions to time (each against the same SB3 run)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads, the same on both sides")
    args = parser.parse_args()
    import torch

    torch.set_num_threads(args.threads)
    print(f"env {args.env}; 2,500 env steps; 3x256 MLPs; batch 256; {args.threads} torch thread(s); "
          f"CPU {cpu_model()}; load {os.getloadavg()}")
    print("| algo | side | updates | wall [s] | env steps/s (with updates) | ours / SB3 |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for algo in args.algos:
            lines, rates = [], []
            for precision in args.precisions:
                mine = ours(algo, args.env, 50, 0, f"{tmp}/{algo}-{precision}-matched", precision, args.threads)
                rates.append(mine["env_steps"] / mine["epoch_s"])
                lines.append(f"| {algo} | zarm-train (her, 50 updates per 50-step episode, {precision}) | "
                             f"{mine['updates']} | {mine['epoch_s']:.1f} | {rates[-1]:.1f} |")
            if args.skip_sb3:
                print("\n".join(line + " - |" for line in lines))
            else:
                theirs = sb3(args.sb3_python, algo, args.env, 2500, args.threads)
                theirs_rate = theirs["env_steps"] / theirs["wall_s"]
                for line, rate in zip(lines, rates):
                    print(line + f" {rate / theirs_rate:.2f}x |")
                print(f"| {algo} | SB3 {algo.upper()} + HerReplayBuffer (train_freq 1, gradient_steps 1) | "
                      f"{theirs['updates']} | {theirs['wall_s']:.1f} | {theirs_rate:.1f} | 1.00x |")
            sys.stdout.flush()
        if args.default_epochs:
            print("\n| algo | our default epoch (2,500 steps, 2,000 updates, 10 test episodes) [s] | rollout [s] | updates [s] |")
            print("|---|---|---|---|")
            for algo in ("ddpg", "td3", "sac"):
                mine = ours(algo, args.env, 40, 10, f"{tmp}/{algo}-default", threads=args.threads)
                print(f"| {algo} | {mine['epoch_s']:.1f} | {mine['rollout_s']:.1f} | {mine['update_s']:.1f} |")
                sys.stdout.flush()


if __name__ == "__main__":
    main()
