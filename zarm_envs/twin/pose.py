"""Conversion between the twin's poses and the Z-Arm controller's MoveL poses.

The twin uses metres and unit quaternions (w, x, y, z) (MuJoCo's order) in the robot base frame.
The controller's MoveL takes [x, y, z] in millimetres and [rx, ry, rz] in degrees, ZYX on the moving
frame: R = Rz(rz) @ Ry(ry) @ Rx(rx) (shared/reference/zarm-s622.md). Both use the same base frame.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np


def _check(name: str, value: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.shape != shape or not np.isfinite(array).all():
        raise ValueError(f"{name} must be {shape[0]} finite numbers, got {value!r}")
    return array


def matrix_to_zyx_deg(rotation: np.ndarray) -> np.ndarray:
    """(rx, ry, rz) [deg] with R = Rz(rz) Ry(ry) Rx(rx); at ry = +-90 deg, rx is set to 0."""
    r = np.asarray(rotation, dtype=np.float64).reshape(3, 3)
    cos_ry = math.hypot(r[0, 0], r[1, 0])
    ry = math.atan2(-r[2, 0], cos_ry)
    if cos_ry > 1e-9:
        rx, rz = math.atan2(r[2, 1], r[2, 2]), math.atan2(r[1, 0], r[0, 0])
    else:  # gimbal lock: only rz - rx (ry = 90) or rz + rx (ry = -90) is defined
        rx, rz = 0.0, math.atan2(-r[0, 1], r[1, 1])
    return np.degrees([rx, ry, rz])


def zyx_deg_to_matrix(rx: float, ry: float, rz: float) -> np.ndarray:
    """R = Rz(rz) @ Ry(ry) @ Rx(rx) from angles in degrees."""
    a, b, c = np.radians([rx, ry, rz])
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    return np.array(
        [
            [cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa],
            [sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa],
            [-sb, cb * sa, cb * ca],
        ]
    )


def pose_to_movel(position_m: np.ndarray, quat_wxyz: np.ndarray) -> np.ndarray:
    """MoveL pose [x, y, z mm, rx, ry, rz deg] of a twin pose (metres, unit quaternion w, x, y, z)."""
    p = _check("position_m", position_m, (3,))
    q = _check("quat_wxyz", quat_wxyz, (4,))
    norm = np.linalg.norm(q)
    if not 0.99 < norm < 1.01:
        raise ValueError(f"quat_wxyz must be a unit quaternion (w, x, y, z), got {quat_wxyz!r} (norm {norm:.4f})")
    rotation = np.empty(9)
    mujoco.mju_quat2Mat(rotation, q / norm)
    return np.concatenate([p * 1000.0, matrix_to_zyx_deg(rotation)])


def movel_to_pose(movel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Twin pose (position [m], quaternion w, x, y, z with w >= 0) of a MoveL pose [mm, mm, mm, deg, deg, deg]."""
    v = _check("movel", movel, (6,))
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, zyx_deg_to_matrix(*v[3:]).ravel())
    if quat[0] < 0:
        quat = -quat
    return v[:3] / 1000.0, quat
