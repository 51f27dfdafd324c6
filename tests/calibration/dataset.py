"""A small dataset folder in the input format, imaged with the homography renderer (no MuJoCo)."""

from pathlib import Path

import cv2
import numpy as np

from calibration.io import write_dataset_files
from calibration.simulate import DEFAULT_CAMERA, random_scenario
from calibration.transforms import invert
from calibration.warp import render_target


def make_dataset(folder: Path, target, n_views: int = 8, seed: int = 0, camera=DEFAULT_CAMERA):
    """Write camera.yaml, target.yaml, images/ and robot_poses.csv; return the scenario (ground truth)."""
    rng = np.random.default_rng(seed)
    scenario = random_scenario(rng, target, camera, n_views=n_views)
    (folder / "images").mkdir(parents=True, exist_ok=True)
    texture = target.texture()
    rows = []
    for i, T_bf in enumerate(scenario.T_base_flange):
        T_ct = invert(scenario.T_base_camera) @ T_bf @ scenario.T_flange_target
        name = f"images/{i:03d}.png"
        cv2.imwrite(str(folder / name), render_target(texture, T_ct, camera, rng=rng))
        rows.append({"image": name, "T_base_flange": T_bf})
    write_dataset_files(folder, camera, target, rows)
    return scenario
