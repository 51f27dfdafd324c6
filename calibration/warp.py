"""Fast target images without a renderer: warp a supersampled target texture by a homography.

The texture is placed at `T_camera_target` and imaged by the pinhole K [r1 r2 t], supersampled and
area-downsampled (so edges are antialiased like a real sensor), then lens distortion, blur and noise are
applied. About a millisecond per 640x480 image; it reproduces real detector behaviour (sub-pixel corner
bias, the pupil-apriltags half-pixel offset), so detection is tested for real, unlike projected corners.
"""

from __future__ import annotations

import functools

import cv2
import numpy as np

from calibration.camera import CameraIntrinsics
from calibration.targets import TargetTexture


def render_target(
    texture: TargetTexture,
    T_camera_target: np.ndarray,
    camera: CameraIntrinsics,
    supersample: int = 4,
    background: int = 110,
    blur_sigma_px: float = 0.5,
    noise_sigma: float = 2.0,
    rng: np.random.Generator | None = None,
) -> np.ndarray:
    """Grey uint8 image (height, width) of the target texture seen by the camera.

    Args:
        texture: target image and its physical extent.
        T_camera_target: pose of the target frame in the camera (OpenCV optical) frame.
        camera: intrinsics; its distortion is applied to the image.
        supersample: supersampling factor per axis.
        background: grey level around the target.
        blur_sigma_px: Gaussian blur after downsampling [px]; 0 for none.
        noise_sigma: standard deviation of additive Gaussian intensity noise [grey levels]; 0 for none.
        rng: random generator for the noise.
    """
    s = int(supersample)
    h_img, w_img = texture.image.shape[:2]
    # texel (j, i) centre -> target-frame metres
    px_w, px_h = texture.width_m / w_img, texture.height_m / h_img
    A = np.array([[px_w, 0.0, px_w / 2 - texture.width_m / 2],
                  [0.0, -px_h, texture.height_m / 2 - px_h / 2],
                  [0.0, 0.0, 1.0]])
    R, t = T_camera_target[:3, :3], T_camera_target[:3, 3]
    # OpenCV pixel centres: low-res u -> high-res s (u + 0.5) - 0.5
    S = np.array([[s, 0.0, (s - 1) / 2], [0.0, s, (s - 1) / 2], [0.0, 0.0, 1.0]])
    H = S @ camera.K @ np.column_stack([R[:, 0], R[:, 1], t]) @ A
    big = cv2.warpPerspective(texture.image, H, (camera.width * s, camera.height * s), flags=cv2.INTER_LINEAR,
                              borderMode=cv2.BORDER_CONSTANT, borderValue=background)
    img = cv2.resize(big.astype(np.float32), (camera.width, camera.height), interpolation=cv2.INTER_AREA)
    if np.any(camera.D != 0):
        map_u, map_v = _undistortion_maps(camera)
        img = cv2.remap(img, map_u, map_v, interpolation=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    if blur_sigma_px > 0:
        img = cv2.GaussianBlur(img, (0, 0), blur_sigma_px)
    if noise_sigma > 0:
        rng = np.random.default_rng() if rng is None else rng
        img = img + rng.normal(0.0, noise_sigma, img.shape)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


def _undistortion_maps(camera: CameraIntrinsics) -> tuple[np.ndarray, np.ndarray]:
    """For each pixel of the distorted image, where it lies in the ideal pinhole image (cached)."""
    key = (camera.width, camera.height, camera.K.tobytes(), camera.D.tobytes())
    return _maps_cached(key)


@functools.lru_cache(maxsize=8)
def _maps_cached(key: tuple) -> tuple[np.ndarray, np.ndarray]:
    width, height = key[0], key[1]
    camera = CameraIntrinsics(width, height, np.frombuffer(key[2]).reshape(3, 3), np.frombuffer(key[3]))
    u, v = np.meshgrid(np.arange(camera.width, dtype=np.float64), np.arange(camera.height, dtype=np.float64))
    pts = np.stack([u.ravel(), v.ravel()], axis=1).reshape(-1, 1, 2)
    ideal = cv2.undistortPoints(pts, camera.K, camera.D, None, camera.K,
                                criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 40, 1e-9))
    ideal = ideal.reshape(camera.height, camera.width, 2).astype(np.float32)
    return ideal[..., 0], ideal[..., 1]
