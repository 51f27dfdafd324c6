"""OpenCV's closed-form hand-eye and robot-world solvers, called the eye-to-hand way round.

Eye-to-hand: the camera is fixed in the base frame, the target rides on the flange, and for every view i

    T_base_camera @ T_camera_target[i] = T_base_flange[i] @ T_flange_target.

- `cv2.calibrateHandEye` solves the eye-in-hand problem T_base_gripper[i] X T_camera_target[i] = const. The
  eye-to-hand problem is that one with the *inverted* flange poses T_flange_base[i] passed as
  "gripper2base"; the returned "cam2gripper" is then T_base_camera.
- `cv2.calibrateRobotWorldHandEye` solves T_camera_world[i] = T_camera_gripper T_gripper_base[i] T_base_world.
  Here the *uninverted* flange poses T_base_flange[i] go in as "base2gripper" and T_camera_target[i] as
  "world2cam"; it returns T_target_flange as "base2world" (OpenCV: the transform of points in its base
  frame into its world frame) and T_camera_base as "gripper2cam". Translations must be shaped (3, 1).
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from calibration.errors import SolverError
from calibration.transforms import invert, make_T, mean_transform

HAND_EYE_METHODS: dict[str, int] = {
    "TSAI": cv2.CALIB_HAND_EYE_TSAI,
    "PARK": cv2.CALIB_HAND_EYE_PARK,
    "HORAUD": cv2.CALIB_HAND_EYE_HORAUD,
    "ANDREFF": cv2.CALIB_HAND_EYE_ANDREFF,
    "DANIILIDIS": cv2.CALIB_HAND_EYE_DANIILIDIS,
}
ROBOT_WORLD_METHODS: dict[str, int] = {
    "SHAH": cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH,
    "LI": cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI,
}
ALL_METHODS: tuple[str, ...] = (*HAND_EYE_METHODS, *ROBOT_WORLD_METHODS)


def closed_form(
    method: str, T_base_flange: Sequence[np.ndarray], T_camera_target: Sequence[np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """Eye-to-hand closed-form estimate with one OpenCV method.

    Args:
        method: one of `ALL_METHODS`.
        T_base_flange: flange poses in the base frame, one per view.
        T_camera_target: target poses in the camera frame (per-view PnP), one per view.

    Returns:
        (T_base_camera, T_flange_target).
    """
    if method in HAND_EYE_METHODS:
        T_flange_base = [invert(T) for T in T_base_flange]
        R, t = cv2.calibrateHandEye(
            [T[:3, :3] for T in T_flange_base], [T[:3, 3].reshape(3, 1) for T in T_flange_base],
            [T[:3, :3] for T in T_camera_target], [T[:3, 3].reshape(3, 1) for T in T_camera_target],
            method=HAND_EYE_METHODS[method])
        T_base_camera = make_T(R, t)
        if not np.all(np.isfinite(T_base_camera)):
            raise SolverError(f"closed form {method} returned non-finite values")
        T_flange_target = mean_transform(
            [T_fb @ T_base_camera @ T_ct for T_fb, T_ct in zip(T_flange_base, T_camera_target)])
        return T_base_camera, T_flange_target
    if method in ROBOT_WORLD_METHODS:
        R_tf, t_tf, R_cb, t_cb = cv2.calibrateRobotWorldHandEye(
            [T[:3, :3] for T in T_camera_target], [T[:3, 3].reshape(3, 1) for T in T_camera_target],
            [T[:3, :3] for T in T_base_flange], [T[:3, 3].reshape(3, 1) for T in T_base_flange],
            method=ROBOT_WORLD_METHODS[method])
        if not (np.all(np.isfinite(R_cb)) and np.all(np.isfinite(t_cb)) and np.all(np.isfinite(R_tf))
                and np.all(np.isfinite(t_tf))):
            raise SolverError(f"closed form {method} returned non-finite values")
        return invert(make_T(R_cb, t_cb)), invert(make_T(R_tf, t_tf))
    raise ValueError(f"unknown closed-form method {method!r}; available: {', '.join(ALL_METHODS)}")
