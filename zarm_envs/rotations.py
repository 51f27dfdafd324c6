"""The one rotation module: Euler angles, quaternions, rotation vectors and the controller's ZYX degrees.

Quaternions are Hamilton; every name says the order: `quat_wxyz` is scalar first (MuJoCo's order),
`quat_xyzw` scalar last (SciPy's and ROS's, and the calibration files'). Matrices are 3x3 numpy arrays that
map vectors of the rotated frame into the reference frame. Only numpy is needed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

_SINGULAR_COS = 4 * np.finfo(np.float64).eps
_ZYX_GIMBAL_COS = 1e-9
_SMALL_ANGLE = 1e-8


def euler_xyz_from_matrix(m: Sequence[float]) -> tuple[float, float, float]:
    """Euler angles (a, b, c) [rad] with R = Rx(a) @ Ry(b) @ Rz(c) (intrinsic x-y-z).

    This is the convention of the object-orientation slice of the Fetch observation
    (gymnasium-robotics' `mat2euler`), including its choice at gimbal lock (a = 0).

    Args:
        m: the rotation matrix as 9 numbers, row-major (MuJoCo's `xmat` layout).
    """
    m00, m01, m02, m10, m11, m12, _, _, m22 = m
    cos_b = math.sqrt(m22 * m22 + m12 * m12)
    b = math.atan2(m02, cos_b)
    if cos_b > _SINGULAR_COS:
        return math.atan2(-m12, m22), b, math.atan2(-m01, m00)
    return 0.0, b, math.atan2(m10, m11)


def matrix_to_zyx_deg(rotation: np.ndarray) -> np.ndarray:
    """(rx, ry, rz) [deg] with R = Rz(rz) @ Ry(ry) @ Rx(rx) (the controller's MoveL angles).

    At ry = +-90 deg (gimbal lock) only rz - rx or rz + rx is defined; rx is set to 0.

    Args:
        rotation: the rotation matrix, 3x3 or 9 numbers row-major.
    """
    r = np.asarray(rotation, dtype=np.float64).reshape(3, 3)
    cos_ry = math.hypot(r[0, 0], r[1, 0])
    ry = math.atan2(-r[2, 0], cos_ry)
    if cos_ry > _ZYX_GIMBAL_COS:
        rx, rz = math.atan2(r[2, 1], r[2, 2]), math.atan2(r[1, 0], r[0, 0])
    else:
        rx, rz = 0.0, math.atan2(-r[0, 1], r[1, 1])
    return np.degrees([rx, ry, rz])


def zyx_deg_to_matrix(rx: float, ry: float, rz: float) -> np.ndarray:
    """R = Rz(rz) @ Ry(ry) @ Rx(rx) from angles [deg] (the controller's MoveL angles)."""
    a, b, c = np.radians([rx, ry, rz])
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    return np.array(
        [
            [cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa],
            [sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa],
            [-sb, cb * sa, cb * ca],
        ]
    )


def quat_xyzw_to_wxyz(quat_xyzw: np.ndarray) -> np.ndarray:
    """Reorder a quaternion from scalar last (x, y, z, w) to scalar first (w, x, y, z)."""
    x, y, z, w = np.asarray(quat_xyzw, float).reshape(4)
    return np.array([w, x, y, z])


def quat_wxyz_to_xyzw(quat_wxyz: np.ndarray) -> np.ndarray:
    """Reorder a quaternion from scalar first (w, x, y, z) to scalar last (x, y, z, w)."""
    w, x, y, z = np.asarray(quat_wxyz, float).reshape(4)
    return np.array([x, y, z, w])


def quat_xyzw_to_matrix(quat_xyzw: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (x, y, z, w); normalised first.

    Raises:
        ValueError: the quaternion has zero or non-finite norm.
    """
    q = np.asarray(quat_xyzw, float).reshape(4)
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


def quat_wxyz_to_matrix(quat_wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (w, x, y, z) (MuJoCo's order); normalised first.

    Raises:
        ValueError: the quaternion has zero or non-finite norm.
    """
    return quat_xyzw_to_matrix(quat_wxyz_to_xyzw(quat_wxyz))


def matrix_to_quat_xyzw(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) with w >= 0 of a rotation matrix (Shepperd's method)."""
    R = np.asarray(rotation, float).reshape(3, 3)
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


def matrix_to_quat_wxyz(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w >= 0 of a rotation matrix (MuJoCo's order)."""
    return quat_xyzw_to_wxyz(matrix_to_quat_xyzw(rotation))


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix of a 3-vector: skew(v) @ u == cross(v, u)."""
    x, y, z = np.asarray(v, float).reshape(3)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rotvec_to_matrix(rotvec: np.ndarray) -> np.ndarray:
    """Rotation matrix of a rotation vector (axis times angle) [rad] (Rodrigues)."""
    w = np.asarray(rotvec, float).reshape(3)
    return rotvecs_to_matrices(w[None])[0]


def rotvecs_to_matrices(rotvecs: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices of (n, 3) rotation vectors [rad] (vectorised Rodrigues)."""
    w = np.asarray(rotvecs, float).reshape(-1, 3)
    theta = np.linalg.norm(w, axis=1)
    small = theta < _SMALL_ANGLE
    safe = np.where(small, 1.0, theta)
    a = np.where(small, 1.0 - theta**2 / 6.0, np.sin(theta) / safe)
    b = np.where(small, 0.5 - theta**2 / 24.0, (1.0 - np.cos(theta)) / safe**2)
    K = np.zeros((len(w), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    return np.eye(3) + a[:, None, None] * K + b[:, None, None] * (K @ K)


def matrix_to_rotvec(rotation: np.ndarray) -> np.ndarray:
    """Rotation vector [rad] (angle in [0, pi]) of a rotation matrix; stable near 0 and pi."""
    q = matrix_to_quat_xyzw(rotation)
    v, w = q[:3], q[3]
    s = float(np.linalg.norm(v))
    if s < 1e-12:
        return 2.0 * v
    return v / s * 2.0 * np.arctan2(s, w)


def rotation_angle(rotation: np.ndarray) -> float:
    """Angle of a rotation matrix [rad], in [0, pi]."""
    return float(np.linalg.norm(matrix_to_rotvec(rotation)))


def rotation_distance(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle of the rotation between two rotation matrices [rad], in [0, pi]."""
    return rotation_angle(np.asarray(R_a, float).T @ np.asarray(R_b, float))


def nearest_rotation(matrix: np.ndarray) -> np.ndarray:
    """The rotation matrix nearest to a 3x3 matrix in the Frobenius norm (SVD projection)."""
    U, _, Vt = np.linalg.svd(np.asarray(matrix, float))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def check_rotation(rotation: np.ndarray, name: str = "rotation", atol: float = 1e-6) -> np.ndarray:
    """Validate a proper rotation matrix (3x3, finite, R^T R = I within `atol`, det > 0); returns it as float.

    Raises:
        ValueError: naming `name` and what is wrong.
    """
    R = np.asarray(rotation, float)
    if R.shape != (3, 3):
        raise ValueError(f"{name} must be 3x3, got shape {R.shape}")
    if not np.all(np.isfinite(R)):
        raise ValueError(f"{name} has non-finite entries")
    if not np.allclose(R.T @ R, np.eye(3), atol=atol) or np.linalg.det(R) < 0:
        raise ValueError(f"{name} is not a proper rotation (R^T R != I or det < 0)")
    return R
