"""`zarm-demo`: a scripted rollout of every env, written as a PNG contact sheet (rows: envs, columns: time).

    zarm-demo --out out/demo.png [--seed 0] [--frames 6] [--size 240]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

import zarm_envs
from zarm_envs.atomic_write import atomic_path
from zarm_envs.episode import run_episode
from zarm_envs.scripted import policy_for


def rollout_frames(env_id: str, seed: int, n_frames: int, size: int, camera: str) -> tuple[list[np.ndarray], float]:
    """Frames at evenly spaced steps of one scripted episode, and whether it succeeded."""
    env = gym.make(env_id, render_mode="rgb_array", width=size, height=size, camera_name=camera)
    keep = set(np.linspace(0, zarm_envs.MAX_EPISODE_STEPS, n_frames).astype(int).tolist())
    episode = run_episode(env, policy_for(env_id), seed, render_at=keep)
    env.close()
    return episode.frames, episode.success


def write_png(image: np.ndarray, path: Path) -> None:
    """Write an RGB image as PNG atomically (a crash never leaves half a file)."""
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        Image.fromarray(image).save(tmp, format="PNG")


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``zarm-demo``; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/demo.png"), help="PNG file to write")
    parser.add_argument("--seed", type=int, default=0, help="reset seed of every episode")
    parser.add_argument("--frames", type=int, default=6, help="frames per episode (columns)")
    parser.add_argument("--size", type=int, default=240, help="frame width and height [px]")
    parser.add_argument("--camera", default="side", help="scene camera: overview, front, side or top")
    parser.add_argument("--envs", nargs="+", default=[i for i in zarm_envs.ENV_IDS if "Dense" not in i])
    args = parser.parse_args(argv)
    try:
        import PIL  # noqa: F401
    except ImportError:
        parser.error("writing PNG needs Pillow: pip install 'zarm-envs[media]'")
    rows = []
    for env_id in args.envs:
        frames, success = rollout_frames(env_id, args.seed, args.frames, args.size, args.camera)
        print(f"{env_id}: scripted episode with seed {args.seed}: {'success' if success else 'failure'}")
        rows.append(np.concatenate(frames, axis=1))
    write_png(np.concatenate(rows, axis=0), args.out)
    print(f"wrote {args.out} ({len(rows)} envs x {args.frames} frames)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
