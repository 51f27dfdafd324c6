"""Rigid transforms as 4x4 numpy arrays: construction, inversion, quaternions, rotation vectors.

Convention: `T_a_b` maps points in frame b into frame a, `p_a = T_a_b @ p_b`. Quaternions are Hamilton;
functions say whether they take or return scalar-last (x, y, z, w) or scalar-first (w, x, y, z).
Only numpy is needed, so `calibration.load` works without OpenCV.
"""

from __future__ import annotations

import numpy as np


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


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix of a 3-vector."""
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rotvec_to_matrix(w: np.ndarray) -> np.ndarray:
    """Rotation matrix of a rotation vector (axis times angle) [rad] (Rodrigues)."""
    w = np.asarray(w, float).reshape(3)
    theta = float(np.linalg.norm(w))
    K = skew(w)
    if theta < 1e-8:
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + np.sin(theta) / theta * K + (1.0 - np.cos(theta)) / theta**2 * K @ K


def rotvecs_to_matrices(w: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices of (n, 3) rotation vectors [rad] (vectorised Rodrigues)."""
    w = np.asarray(w, float).reshape(-1, 3)
    theta = np.linalg.norm(w, axis=1)
    small = theta < 1e-8
    safe = np.where(small, 1.0, theta)
    a = np.where(small, 1.0 - theta**2 / 6.0, np.sin(theta) / safe)
    b = np.where(small, 0.5 - theta**2 / 24.0, (1.0 - np.cos(theta)) / safe**2)
    K = np.zeros((len(w), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    return np.eye(3) + a[:, None, None] * K + b[:, None, None] * (K @ K)


def matrix_to_rotvec(R: np.ndarray) -> np.ndarray:
    """Rotation vector [rad] of a rotation matrix; stable near 0 and pi."""
    q = matrix_to_quat_xyzw(R)
    v, w = q[:3], q[3]
    if w < 0:
        v, w = -v, -w
    s = float(np.linalg.norm(v))
    if s < 1e-12:
        return 2.0 * v
    return v / s * 2.0 * np.arctan2(s, w)


def rotation_angle(R: np.ndarray) -> float:
    """Angle of a rotation matrix [rad], in [0, pi]."""
    return float(np.linalg.norm(matrix_to_rotvec(R)))


def rotation_distance(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle of the rotation between two rotation matrices [rad]."""
    return rotation_angle(R_a.T @ R_b)


def quat_xyzw_to_matrix(q_xyzw: np.ndarray) -> np.ndarray:
    """Rotation matrix of a Hamilton quaternion given scalar last (x, y, z, w); normalised first."""
    q = np.asarray(q_xyzw, float).reshape(4)
    n = float(np.linalg.norm(q))
    if not np.isfinite(n) or n < 1e-9:
        raise ValueError(f"quaternion {q.tolist()} has zero or non-finite norm")
    x, y, z, w = q / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quat_xyzw(R: np.ndarray) -> np.ndarray:
    """Hamilton quaternion (x, y, z, w), w >= 0, of a rotation matrix (Shepperd's method)."""
    R = np.asarray(R, float)
    tr = np.trace(R)
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, 0.25 * s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s, (R[2, 1] - R[1, 2]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s, (R[0, 2] - R[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s, (R[1, 0] - R[0, 1]) / s]
    q = np.asarray(q)
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def xyzw_to_wxyz(q_xyzw: np.ndarray) -> np.ndarray:
    """Reorder a quaternion from scalar last to scalar first (MuJoCo's order)."""
    x, y, z, w = np.asarray(q_xyzw, float).reshape(4)
    return np.array([w, x, y, z])


def project_to_rotation(M: np.ndarray) -> np.ndarray:
    """Nearest rotation matrix (Frobenius norm) to a 3x3 matrix."""
    U, _, Vt = np.linalg.svd(M)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def mean_transform(Ts: list[np.ndarray]) -> np.ndarray:
    """Chordal mean of rigid transforms: mean translation, rotation projected from the mean matrix."""
    Ts = np.asarray(Ts, float)
    return make_T(project_to_rotation(Ts[:, :3, :3].mean(axis=0)), Ts[:, :3, 3].mean(axis=0))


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
    R = T[:3, :3]
    if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
        raise ValueError(f"{name} rotation block is not a proper rotation (R^T R != I or det < 0)")
    return T
