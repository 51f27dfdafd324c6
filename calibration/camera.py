"""Pinhole camera with OpenCV's 5-coefficient distortion, in OpenCV's pixel convention.

Pixel convention: the centre of the top-left pixel is (0, 0); u grows to the right, v downwards. The camera
frame is OpenCV optical: x right, y down, z forward [m].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class CameraIntrinsics:
    """Camera intrinsics as in `camera.yaml`.

    Attributes:
        width: image width [px].
        height: image height [px].
        K: 3x3 camera matrix [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] [px].
        D: distortion (k1, k2, p1, p2, k3), OpenCV's model.
    """

    width: int
    height: int
    K: np.ndarray
    D: np.ndarray

    def __post_init__(self) -> None:
        K = np.asarray(self.K, float)
        D = np.asarray(self.D, float).reshape(-1)
        if K.shape != (3, 3):
            raise ValueError(f"K must be a 3x3 matrix, got shape {K.shape}")
        if D.shape != (5,):
            raise ValueError(f"D must have 5 coefficients (k1, k2, p1, p2, k3), got {D.size}")
        if not (np.all(np.isfinite(K)) and np.all(np.isfinite(D))):
            raise ValueError("K and D must be finite")
        if K[0, 0] <= 0 or K[1, 1] <= 0 or not np.allclose(K[2], [0, 0, 1]) or K[1, 0] != 0 or K[0, 1] != 0:
            raise ValueError(f"K must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0, got {K.tolist()}")
        if int(self.width) != self.width or int(self.height) != self.height or self.width < 1 or self.height < 1:
            raise ValueError(f"width and height must be positive integers, got {self.width} x {self.height}")
        object.__setattr__(self, "width", int(self.width))
        object.__setattr__(self, "height", int(self.height))
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "D", D)

    @classmethod
    def from_fov(cls, width: int, height: int, f_px: float, D: np.ndarray | None = None) -> CameraIntrinsics:
        """Square pixels of focal length `f_px` [px], principal point at the image centre."""
        K = np.array([[f_px, 0.0, (width - 1) / 2], [0.0, f_px, (height - 1) / 2], [0.0, 0.0, 1.0]])
        return cls(width, height, K, np.zeros(5) if D is None else np.asarray(D, float))

    def project(self, points_camera: np.ndarray) -> np.ndarray:
        """Pixel coordinates (N, 2) of (N, 3) points in the camera frame [m], with distortion."""
        return project(points_camera, self.K, self.D)

    def to_dict(self) -> dict[str, Any]:
        """The `camera.yaml` mapping."""
        return {"width": self.width, "height": self.height, "K": self.K.tolist(), "D": self.D.tolist()}


def project(points_camera: np.ndarray, K: np.ndarray, D: np.ndarray) -> np.ndarray:
    """Project (..., 3) camera-frame points [m] to (..., 2) pixels with OpenCV's distortion model."""
    p = np.asarray(points_camera, float)
    x = p[..., 0] / p[..., 2]
    y = p[..., 1] / p[..., 2]
    k1, k2, p1, p2, k3 = D
    r2 = x * x + y * y
    radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))
    xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x)
    yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y
    u = K[0, 0] * xd + K[0, 1] * yd + K[0, 2]
    v = K[1, 1] * yd + K[1, 2]
    return np.stack([u, v], axis=-1)
