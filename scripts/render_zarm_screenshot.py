"""Render the pictures of the model folders (assets/<model>/<model>.png), headless.

`zarm_s622.png` shows the arm at work in ZArmPickAndPlace-v0; `z_efg_100.png` and `fetch_gripper.png`
show each gripper's `scene.xml` from its default free camera (the scene's `statistic` and `visual/global`).
Run it from the repository root as a module, so that the checkout's `zarm_envs` builds the env:

    MUJOCO_GL=egl python -m scripts.render_zarm_screenshot                # every picture
    MUJOCO_GL=egl python -m scripts.render_zarm_screenshot z_efg_100      # only the named ones
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("MUJOCO_GL", "egl")

from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
from PIL import Image

import zarm_envs  # noqa: F401  (registers the ids)
from zarm_envs.atomic_write import atomic_path

ASSETS = Path(__file__).resolve().parents[1] / "assets"
WIDTH, HEIGHT = 640, 480
"""Picture size [px]."""


def zarm_picture() -> np.ndarray:
    """The arm lowering its open gripper towards the cube, seen from the `overview` camera."""
    env = gym.make("ZArmPickAndPlace-v0", render_mode="rgb_array", width=WIDTH, height=HEIGHT, camera_name="overview")
    env.reset(seed=3)
    for _ in range(4):
        env.step(np.array([0.0, 0.0, -0.5, 1.0], dtype=np.float32))
    image = env.render()
    env.close()
    return image


def scene_picture(scene: Path) -> np.ndarray:
    """A model folder's scene at its first keyframe (or at rest), from the scene's default free camera."""
    model = mujoco.MjModel.from_xml_path(str(scene))
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    camera = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, camera)
    with mujoco.Renderer(model, height=HEIGHT, width=WIDTH) as renderer:
        renderer.update_scene(data, camera)
        return renderer.render()


PICTURES = {
    "zarm_s622": zarm_picture,
    "z_efg_100": lambda: scene_picture(ASSETS / "z_efg_100" / "scene.xml"),
    "fetch_gripper": lambda: scene_picture(ASSETS / "fetch_gripper" / "scene.xml"),
}
"""How each model folder's picture is made."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("models", nargs="*", help=f"model folders to render, of {', '.join(PICTURES)} (default: all)")
    models = parser.parse_args().models or list(PICTURES)
    unknown = sorted(set(models) - set(PICTURES))
    if unknown:
        parser.error(f"no picture for {', '.join(unknown)}; available: {', '.join(PICTURES)}")
    for name in models:
        path = ASSETS / name / f"{name}.png"
        with atomic_path(path) as tmp:
            Image.fromarray(PICTURES[name]()).save(tmp)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
