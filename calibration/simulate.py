"""Seeded synthetic eye-to-hand scenarios (no renderer): camera and target mounts, flange poses, corners.

Used by the tests and `python -m benchmarks.calibration.accuracy`. The camera looks at the Z-Arm workspace from
about `distance_m`; each view puts the target at a random depth and image position, tilted up to
`max_tilt_deg` towards the camera and spun about its normal, so every corner stays inside the image.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from calibration.camera import CameraIntrinsics
from calibration.problem import View
from calibration.targets import Target
from calibration.transforms import invert, make_T, transform_points
from zarm_envs.rotations import rotvec_to_matrix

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


PLAN_IMAGE_POSITIONS = ((0.5, 0.5), (0.22, 0.25), (0.78, 0.25), (0.78, 0.75), (0.22, 0.75))
"""Where the view plan puts the target centre, as fractions of the image width and height."""


def planned_target_pose(rng: np.random.Generator, k: int, n_views: int, target: Target, camera: CameraIntrinsics,
                        distance_m: float = 0.9, depth_spread_m: float = 0.2, tilt_deg: tuple[float, float] = (30.0, 45.0),
                        shrink: float = 1.0, margin_px: float = 20.0, phase: float = 0.0, tries: int = 200) -> np.ndarray:
    """T_camera_target of view `k` of the documented view plan (`view_plan`), with a small random jitter.

    View k: the target centre at image position `PLAN_IMAGE_POSITIONS[k % 5]` (centre, four points near the
    image corners) and depth `distance_m + (-1, 0, 1)[(k // 5) % 3] * depth_spread_m` (15 views: every image
    position at every depth); tilted away from facing the camera by `tilt_deg` (30-45 deg) about an in-plane
    axis at angle `phase + 360 deg * ((7 k) mod n) / n` (every tilt direction once); spun about its normal by
    `-90 + 180 * ((4 k) mod n) / (n - 1)` deg. Jitter: +-4 % of the image in position, +-3 cm in depth,
    +-10 deg in spin. `shrink` (0-1] scales the image offset from the centre, the depth offset and the tilt
    (a view the robot cannot reach is retried closer to the middle of the plan). When the corners leave the
    image, the jitter is redrawn and the offsets shrink further.
    """
    corners = target.object_points(np.arange(target.max_corners))
    extent = np.abs(corners[:, :2]).max()
    square = np.array([[-extent, -extent, 0], [extent, -extent, 0], [extent, extent, 0], [-extent, extent, 0]])
    fu, fv = PLAN_IMAGE_POSITIONS[k % len(PLAN_IMAGE_POSITIONS)]
    level = (-1.0, 0.0, 1.0)[(k // len(PLAN_IMAGE_POSITIONS)) % 3]
    az = phase + 2 * np.pi * ((k * 7) % n_views) / n_views
    spin = np.radians(-90.0 + 180.0 * ((k * 4) % n_views) / max(n_views - 1, 1))
    for attempt in range(tries):
        f = shrink * (1.0 - 0.5 * attempt / tries)
        tilt = np.radians(rng.uniform(*tilt_deg)) * f
        axis = np.array([np.cos(az), np.sin(az), 0.0])
        R = np.diag([1.0, -1.0, -1.0]) @ rotvec_to_matrix(axis * tilt) @ rotvec_to_matrix(
            [0.0, 0.0, spin + np.radians(rng.uniform(-10.0, 10.0))])
        z = distance_m + level * depth_spread_m * f + rng.uniform(-0.03, 0.03)
        u = (0.5 + (fu - 0.5) * f + rng.uniform(-0.04, 0.04)) * camera.width
        v = (0.5 + (fv - 0.5) * f + rng.uniform(-0.04, 0.04)) * camera.height
        T = make_T(R, z * np.linalg.solve(camera.K, [u, v, 1.0]))
        uv = camera.project(transform_points(T, square))
        if (np.all(uv[:, 0] > margin_px) and np.all(uv[:, 0] < camera.width - 1 - margin_px)
                and np.all(uv[:, 1] > margin_px) and np.all(uv[:, 1] < camera.height - 1 - margin_px)):
            return T
    raise RuntimeError("could not place the target inside the image")


PLAN_SHRINK = (1.0, 0.85, 0.7, 0.55, 0.4)
"""Successive `shrink` factors the view plan tries for a view that is unreachable or below the table."""


def view_plan(rng: np.random.Generator, target: Target, camera: CameraIntrinsics, T_base_camera: np.ndarray,
              T_flange_target: np.ndarray, n_views: int = 15, distance_m: float = 0.9,
              reachable: Callable[[np.ndarray], bool] | None = None, min_height_m: float = 0.02) -> np.ndarray:
    """(n, 4, 4) flange poses of the documented view plan (`planned_target_pose`), reachable and above the table.

    A view whose target corners are below `min_height_m` in the base frame, or for which
    `reachable(T_base_flange)` is False, is retried with the next `PLAN_SHRINK` factor (nearer the middle of
    the plan, less tilt); if all fail, random views (`random_target_pose`) are drawn until one passes.
    """
    corners = target.object_points(np.arange(target.max_corners))
    phase = rng.uniform(0.0, 2 * np.pi)

    def ok(T_ct: np.ndarray) -> np.ndarray | None:
        T_bf = T_base_camera @ T_ct @ invert(T_flange_target)
        if transform_points(T_base_camera @ T_ct, corners)[:, 2].min() < min_height_m:
            return None
        return T_bf if reachable is None or reachable(T_bf) else None

    poses = []
    for k in range(n_views):
        T_bf = None
        for shrink in PLAN_SHRINK:
            T_bf = ok(planned_target_pose(rng, k, n_views, target, camera, distance_m, shrink=shrink, phase=phase))
            if T_bf is not None:
                break
        while T_bf is None:
            T_bf = ok(random_target_pose(rng, target, camera, (distance_m - 0.2, distance_m + 0.2), 45.0))
        poses.append(T_bf)
    return np.asarray(poses)


def planned_scenario(rng: np.random.Generator, target: Target, camera: CameraIntrinsics = DEFAULT_CAMERA,
                     n_views: int = 15, distance_m: float = 0.9,
                     reachable: Callable[[np.ndarray], bool] | None = None) -> Scenario:
    """Like `random_scenario` (same mounts) with the flange poses of the documented `view_plan`."""
    T_base_camera, T_flange_target = random_mounts(rng, distance_m)
    return Scenario(T_base_camera, T_flange_target,
                    view_plan(rng, target, camera, T_base_camera, T_flange_target, n_views, distance_m, reachable))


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
