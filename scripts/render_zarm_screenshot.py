"""Render the screenshot of the Z-Arm S622 model folder (assets/zarm_s622/zarm_s622.png) with the package."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np
from PIL import Image

import zarm_envs  # noqa: F401  (registers the ids)
from zarm_envs._paths import assets_dir


def main() -> None:
    env = gym.make("ZArmPickAndPlace-v0", render_mode="rgb_array", width=640, height=480, camera_name="overview")
    env.reset(seed=3)
    for _ in range(4):
        env.step(np.array([0.0, 0.0, -0.5, 1.0], dtype=np.float32))
    path = assets_dir() / "zarm_s622" / "zarm_s622.png"
    Image.fromarray(env.render()).save(path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
