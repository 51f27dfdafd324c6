"""Rigid transforms as 4x4 numpy arrays: construction, inversion, validation, averaging, errors.

Convention: `T_a_b` maps points in frame b into frame a, `p_a = T_a_b @ p_b`. Rotations (quaternions in
both orders, rotation vectors, angles) are in `zarm_envs.rotations`. Only numpy is needed, so
`calibration.load` works without OpenCV.
"""

from __future__ import annotations

import numpy as np

from zarm_envs.rotations import check_rotation, nearest_rotation, rotation_distance


def make_T(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """4x4 transform from a 3x3 rotation and a translation [m]."""
    T = np.eye(4)
    T[:3, :3] = np.asarray(R, float)
    T[:3, 3] = np.asarray(t, float).reshape(3)
    return T


def invert(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid transform: `invert(T_a_b)` is `T_b_a`."""
    R, t = T[:3, :3], T[:3, 3]
    return make_T(R.T, -R.T @ t)


def transform_points(T_a_b: np.ndarray, points_b: np.ndarray) -> np.ndarray:
    """Map (N, 3) points from frame b into frame a [m]."""
    p = np.asarray(points_b, float).reshape(-1, 3)
    return p @ T_a_b[:3, :3].T + T_a_b[:3, 3]


def mean_transform(Ts: list[np.ndarray]) -> np.ndarray:
    """Chordal mean of rigid transforms: mean translation, rotation projected from the mean matrix."""
    Ts = np.asarray(Ts, float)
    return make_T(nearest_rotation(Ts[:, :3, :3].mean(axis=0)), Ts[:, :3, 3].mean(axis=0))


def transform_error(T_est: np.ndarray, T_true: np.ndarray) -> tuple[float, float]:
    """Translation error [m] and rotation error [rad] between two transforms of the same frames."""
    return float(np.linalg.norm(T_est[:3, 3] - T_true[:3, 3])), rotation_distance(T_est[:3, :3], T_true[:3, :3])


def check_transform(T: np.ndarray, name: str = "transform") -> np.ndarray:
    """Validate a 4x4 rigid transform (shape, finite, orthonormal rotation, last row 0 0 0 1)."""
    T = np.asarray(T, float)
    if T.shape != (4, 4):
        raise ValueError(f"{name} must be 4x4, got shape {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError(f"{name} has non-finite entries")
    if not np.allclose(T[3], [0, 0, 0, 1], atol=1e-9):
        raise ValueError(f"{name} last row must be [0, 0, 0, 1], got {T[3].tolist()}")
    check_rotation(T[:3, :3], f"{name} rotation block")
    return T
