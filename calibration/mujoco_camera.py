"""A fitted camera as a MuJoCo `<camera>`: pose in MuJoCo's camera convention and explicit intrinsics.

MuJoCo cameras look along their -z axis with y up; the OpenCV optical frame looks along +z with y down, so
R_parent_mujococam = R_parent_opencv @ diag(1, -1, -1). Intrinsics are given as `focalpixel`,
`principalpixel`, `resolution` and `sensorsize` (which MuJoCo requires with them; its value cancels out).
MuJoCo renders ideal pinhole images: lens distortion D is not reproduced, so compare renders with
undistorted real images (cv2.undistort with K, D).

Principal point (pinned by tests/calibration/test_mujoco_camera.py, render and detect):
    principalpixel = ((width - 1) / 2 - cx, (height - 1) / 2 - cy)
i.e. the offset of the image centre from the principal point (both signs flipped relative to "principal point
minus centre"); MuJoCo's centre is ((width - 1) / 2, (height - 1) / 2) in OpenCV's pixel convention.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from calibration.transforms import check_transform, matrix_to_quat_xyzw, xyzw_to_wxyz

OPENCV_TO_MUJOCO = np.diag([1.0, -1.0, -1.0])
"""R_opencv_mujococam: the MuJoCo camera frame expressed in the OpenCV optical frame (and its inverse)."""

PIXEL_PITCH_M = 3e-6
"""Nominal pixel pitch used for `sensorsize` [m]; any value gives the same image."""


@dataclass(frozen=True)
class MujocoCamera:
    """Everything a MuJoCo `<camera>` needs to reproduce a calibrated camera (stable interface).

    Attributes:
        pos: camera position in the parent frame [m].
        quat: orientation in the parent frame, scalar first (w, x, y, z), MuJoCo camera convention.
        xyaxes: the same orientation as MJCF `xyaxes` (camera x then y axis in the parent frame).
        resolution: (width, height) [px].
        focalpixel: (fx, fy) [px].
        principalpixel: principal point offset from the image centre, MuJoCo's sign (see module doc) [px].
        sensorsize: sensor (width, height) [m] at `PIXEL_PITCH_M` per pixel.
        fovy: vertical field of view [deg], for code that can only set fovy (it ignores an off-centre
            principal point and fx != fy).
    """

    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    xyaxes: tuple[float, float, float, float, float, float]
    resolution: tuple[int, int]
    focalpixel: tuple[float, float]
    principalpixel: tuple[float, float]
    sensorsize: tuple[float, float]
    fovy: float

    def mjcf_attributes(self) -> dict[str, Any]:
        """Keyword arguments for `body.add("camera", name=..., **attrs)` in dm_control.mjcf (or MjSpec).

        Uses `quat` (not `xyaxes`) and the explicit intrinsics (not `fovy`); `mode` is "fixed".
        """
        return {"mode": "fixed", "pos": list(self.pos), "quat": list(self.quat),
                "resolution": list(self.resolution), "focalpixel": list(self.focalpixel),
                "principalpixel": list(self.principalpixel), "sensorsize": list(self.sensorsize)}

    def mjcf_xml(self, name: str = "calibrated") -> str:
        """The `<camera .../>` element as an MJCF string."""
        attrs = {"name": name, **self.mjcf_attributes()}
        text = " ".join(f'{k}="{_fmt(v)}"' for k, v in attrs.items())
        return f"<camera {text}/>"


def _fmt(v: Any) -> str:
    if isinstance(v, (list, tuple)):
        return " ".join(_fmt(x) for x in v)
    if isinstance(v, float):
        return repr(round(v, 12))
    return str(v)


def mujoco_camera(T_parent_camera: np.ndarray, K: np.ndarray, width: int, height: int) -> MujocoCamera:
    """MuJoCo camera of an OpenCV camera at `T_parent_camera` with camera matrix K [px] and size [px]."""
    T = check_transform(T_parent_camera, "T_parent_camera")
    K = np.asarray(K, float)
    R_mj = T[:3, :3] @ OPENCV_TO_MUJOCO
    fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
    return MujocoCamera(
        pos=tuple(float(x) for x in T[:3, 3]),
        quat=tuple(float(x) for x in xyzw_to_wxyz(matrix_to_quat_xyzw(R_mj))),
        xyaxes=tuple(float(x) for x in np.concatenate([R_mj[:, 0], R_mj[:, 1]])),
        resolution=(int(width), int(height)),
        focalpixel=(float(fx), float(fy)),
        principalpixel=(float((width - 1) / 2 - cx), float((height - 1) / 2 - cy)),
        sensorsize=(width * PIXEL_PITCH_M, height * PIXEL_PITCH_M),
        fovy=float(np.degrees(2 * np.arctan2(height / 2, fy))),
    )
