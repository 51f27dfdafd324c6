"""Conversion between the twin's poses and the Z-Arm controller's MoveL poses.

The twin uses metres and unit quaternions (w, x, y, z) (MuJoCo's order) in the robot base frame.
The controller's MoveL takes [x, y, z] in millimetres and [rx, ry, rz] in degrees, ZYX on the moving
frame: R = Rz(rz) @ Ry(ry) @ Rx(rx) (shared/reference/zarm-s622.md). Both use the same base frame.
"""

from __future__ import annotations

import numpy as np

from zarm_envs.rotations import matrix_to_quat_wxyz, matrix_to_zyx_deg, quat_wxyz_to_matrix, zyx_deg_to_matrix


def _check(name: str, value: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.shape != shape or not np.isfinite(array).all():
        raise ValueError(f"{name} must be {shape[0]} finite numbers, got {value!r}")
    return array


def pose_to_movel(position_m: np.ndarray, quat_wxyz: np.ndarray) -> np.ndarray:
    """MoveL pose [x, y, z mm, rx, ry, rz deg] of a twin pose (metres, unit quaternion w, x, y, z)."""
    p = _check("position_m", position_m, (3,))
    q = _check("quat_wxyz", quat_wxyz, (4,))
    norm = np.linalg.norm(q)
    if not 0.99 < norm < 1.01:
        raise ValueError(f"quat_wxyz must be a unit quaternion (w, x, y, z), got {quat_wxyz!r} (norm {norm:.4f})")
    return np.concatenate([p * 1000.0, matrix_to_zyx_deg(quat_wxyz_to_matrix(q))])


def movel_to_pose(movel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Twin pose (position [m], quaternion w, x, y, z with w >= 0) of a MoveL pose [mm, mm, mm, deg, deg, deg]."""
    v = _check("movel", movel, (6,))
    return v[:3] / 1000.0, matrix_to_quat_wxyz(zyx_deg_to_matrix(*v[3:]))
