"""Seeded synthetic eye-to-hand scenarios (no renderer): camera and target mounts, flange poses, corners.

Used by the tests and `benchmarks/calibration_accuracy.py`. The camera looks at the Z-Arm workspace from
about `distance_m`; each view puts the target at a random depth and image position, tilted up to
`max_tilt_deg` towards the camera and spun about its normal, so every corner stays inside the image.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from calibration.camera import CameraIntrinsics
from calibration.problem import View
from calibration.targets import Target
from calibration.transforms import invert, make_T, rotvec_to_matrix, transform_points

WORKSPACE_CENTRE = np.array([-0.35, 0.0, 0.25])
"""A point in front of the Z-Arm S622 the camera looks at, base frame [m]."""

DEFAULT_CAMERA = CameraIntrinsics.from_fov(640, 480, 600.0)
"""640 x 480, f = 600 px, no distortion: the setting of the accuracy targets."""


class Scenario(NamedTuple):
    """Ground truth of one synthetic calibration.

    Attributes:
        T_base_camera: true camera pose (OpenCV optical) in the base frame.
        T_flange_target: true target pose in the flange frame.
        T_base_flange: (n, 4, 4) true flange poses.
    """

    T_base_camera: np.ndarray
    T_flange_target: np.ndarray
    T_base_flange: np.ndarray


def look_at(position: np.ndarray, target: np.ndarray, up: np.ndarray | None = None) -> np.ndarray:
    """T_base_camera of an OpenCV optical camera at `position` looking at `target` (image up ~ `up`, default +z)."""
    up = np.array([0.0, 0.0, 1.0]) if up is None else np.asarray(up, float)
    z = np.asarray(target, float) - np.asarray(position, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    return make_T(np.column_stack([x, np.cross(z, x), z]), position)


def random_mounts(rng: np.random.Generator, distance_m: float = 0.9) -> tuple[np.ndarray, np.ndarray]:
    """A random (T_base_camera, T_flange_target): camera about `distance_m` from the workspace centre."""
    az = np.radians(180.0 + rng.uniform(-50.0, 50.0))
    el = np.radians(rng.uniform(20.0, 45.0))
    direction = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    lookat = WORKSPACE_CENTRE + rng.uniform(-0.05, 0.05, 3)
    T_base_camera = look_at(lookat + distance_m * direction, lookat)
    tilt = rng.normal(size=3) * [1, 1, 0]
    R_ft = rotvec_to_matrix([0.0, 0.0, rng.uniform(-np.pi, np.pi)]) @ rotvec_to_matrix(
        tilt / np.linalg.norm(tilt) * np.radians(rng.uniform(0.0, 5.0)))
    t_ft = np.array([rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(0.005, 0.03)])
    return T_base_camera, make_T(R_ft, t_ft)


def random_target_pose(rng: np.random.Generator, target: Target, camera: CameraIntrinsics,
                       depth_m: tuple[float, float] = (0.8, 1.0), max_tilt_deg: float = 45.0,
                       margin_px: float = 20.0) -> np.ndarray:
    """A T_camera_target with the target facing the camera and all its corners in the image."""
    corners = target.object_points(np.arange(target.max_corners))
    extent = np.abs(corners[:, :2]).max()
    square = np.array([[-extent, -extent, 0], [extent, -extent, 0], [extent, extent, 0], [-extent, extent, 0]])
    for _ in range(1000):
        axis = rng.normal(size=2)
        axis = np.array([*axis / np.linalg.norm(axis), 0.0])
        tilt = np.radians(max_tilt_deg) * np.sqrt(rng.uniform())  # uniform over the tilt disc
        R = np.diag([1.0, -1.0, -1.0]) @ rotvec_to_matrix(axis * tilt) @ rotvec_to_matrix(
            [0.0, 0.0, rng.uniform(-np.pi / 2, np.pi / 2)])
        z = rng.uniform(*depth_m)
        u = rng.uniform(0.15, 0.85) * camera.width
        v = rng.uniform(0.15, 0.85) * camera.height
        t = z * np.linalg.solve(camera.K, [u, v, 1.0])
        T = make_T(R, t)
        uv = camera.project(transform_points(T, square))
        if (np.all(uv[:, 0] > margin_px) and np.all(uv[:, 0] < camera.width - 1 - margin_px)
                and np.all(uv[:, 1] > margin_px) and np.all(uv[:, 1] < camera.height - 1 - margin_px)):
            return T
    raise RuntimeError("could not place the target inside the image")


def random_scenario(rng: np.random.Generator, target: Target, camera: CameraIntrinsics = DEFAULT_CAMERA,
                    n_views: int = 15, distance_m: float = 0.9, depth_spread_m: float = 0.2,
                    max_tilt_deg: float = 45.0) -> Scenario:
    """Camera and target mounts and `n_views` flange poses that keep the target in view.

    Args:
        rng: random generator (the scenario is a function of its state).
        target: the target (its extent keeps the corners inside the image).
        camera: intrinsics.
        n_views: number of flange poses.
        distance_m: camera to workspace-centre distance [m]; target depths are this +- `depth_spread_m`.
        depth_spread_m: half range of the target depth [m].
        max_tilt_deg: largest tilt of the target away from facing the camera [deg].
    """
    T_base_camera, T_flange_target = random_mounts(rng, distance_m)
    lo, hi = distance_m - depth_spread_m, distance_m + depth_spread_m
    T_bf = [T_base_camera @ random_target_pose(rng, target, camera, (lo, hi), max_tilt_deg) @ invert(T_flange_target)
            for _ in range(n_views)]
    return Scenario(T_base_camera, T_flange_target, np.asarray(T_bf))


def perturb_pose(rng: np.random.Generator, T: np.ndarray, sigma_m: float, sigma_rad: float) -> np.ndarray:
    """T with Gaussian noise of `sigma_m` per axis on the translation and `sigma_rad` per axis of rotation."""
    return make_T(rotvec_to_matrix(rng.normal(0.0, sigma_rad, 3)) @ T[:3, :3], T[:3, 3] + rng.normal(0.0, sigma_m, 3))


def corner_views(rng: np.random.Generator, scenario: Scenario, target: Target,
                 camera: CameraIntrinsics = DEFAULT_CAMERA, noise_px: float = 0.5,
                 pose_noise_m: float = 0.0, pose_noise_rad: float = 0.0) -> list[View]:
    """Views with every corner projected and Gaussian noise of `noise_px` per pixel coordinate.

    The recorded flange poses get Gaussian noise `pose_noise_m` [m] / `pose_noise_rad` [rad] per axis
    (robot pose noise); the corners are generated from the true poses.
    """
    ids = np.arange(target.max_corners)
    P = target.object_points(ids)
    views = []
    for i, T_bf in enumerate(scenario.T_base_flange):
        T_ct = invert(scenario.T_base_camera) @ T_bf @ scenario.T_flange_target
        uv = camera.project(transform_points(T_ct, P)) + rng.normal(0.0, noise_px, (len(P), 2))
        T_rec = perturb_pose(rng, T_bf, pose_noise_m, pose_noise_rad) if (pose_noise_m or pose_noise_rad) else T_bf
        views.append(View(f"view{i:02d}", T_rec, uv, P))
    return views
