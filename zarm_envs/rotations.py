"""Rotation helpers with the conventions of the Fetch observation."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

_SINGULAR_COS = 4 * np.finfo(np.float64).eps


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
