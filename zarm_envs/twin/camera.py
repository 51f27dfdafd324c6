"""A real camera described for the twin: pose in the base frame and pinhole intrinsics, as a MuJoCo `<camera>`.

MuJoCo cameras look along their -z axis with y up; the OpenCV optical frame looks along +z with y down, so
R_parent_mujococam = R_parent_opencv @ diag(1, -1, -1). Intrinsics are given as `focalpixel`,
`principalpixel`, `resolution` and `sensorsize` (which MuJoCo requires with them; its value cancels out).
MuJoCo renders ideal pinhole images: lens distortion is not reproduced, so compare renders with undistorted
real images.

Principal point (pinned by tests/calibration/test_camera_description.py, render and detect):
    principalpixel = ((width - 1) / 2 - cx, (height - 1) / 2 - cy)
i.e. the offset of the image centre from the principal point; MuJoCo's centre is ((width - 1) / 2,
(height - 1) / 2) in OpenCV's pixel convention.

`zarm-calibrate fit` writes a `CameraDescription` as `twin_camera.json`; `ZArmEnv(camera=...)` places its
`rgbd` camera from one.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from zarm_envs.atomic_write import write_text_atomic
from zarm_envs.rotations import check_rotation, matrix_to_quat_wxyz, quat_wxyz_to_matrix

FILE_FORMAT = "zarm-twin-camera/1"
"""The `format` value of a camera file."""
OPENCV_TO_MUJOCO = np.diag([1.0, -1.0, -1.0])
"""R_opencv_mujococam: the MuJoCo camera frame expressed in the OpenCV optical frame (and its inverse)."""
PIXEL_PITCH_M = 3e-6
"""Nominal pixel pitch used for `sensorsize` [m]; any value gives the same image."""
_FIELDS = ("pos", "quat_wxyz", "resolution", "focalpixel", "principalpixel")


def _numbers(name: str, value: Any, n: int) -> tuple[float, ...]:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        array = None
    if array is None or array.shape != (n,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be {n} finite numbers, got {value!r}")
    return tuple(float(x) for x in array)


@dataclass(frozen=True)
class CameraDescription:
    """Everything a MuJoCo `<camera>` needs to reproduce a calibrated pinhole camera.

    Attributes:
        pos: camera position in the parent frame (the robot base frame unless said otherwise) [m].
        quat_wxyz: orientation in the parent frame, unit quaternion (w, x, y, z), MuJoCo camera convention.
        resolution: (width, height) [px].
        focalpixel: (fx, fy) [px].
        principalpixel: offset of the image centre from the principal point, MuJoCo's sign (module doc) [px].

    Raises:
        ValueError: a field has the wrong length, a non-finite or non-positive value, or the quaternion is not
            unit (the message names the field and the value).
    """

    pos: tuple[float, float, float]
    quat_wxyz: tuple[float, float, float, float]
    resolution: tuple[int, int]
    focalpixel: tuple[float, float]
    principalpixel: tuple[float, float]

    def __post_init__(self) -> None:
        quat = _numbers("quat_wxyz", self.quat_wxyz, 4)
        norm = math.sqrt(sum(x * x for x in quat))
        if abs(norm - 1.0) > 1e-6:
            raise ValueError(f"quat_wxyz must be a unit quaternion (w, x, y, z), got {self.quat_wxyz!r} (norm {norm})")
        resolution = _numbers("resolution", self.resolution, 2)
        if any(r < 1 or r != int(r) for r in resolution):
            raise ValueError(
                f"resolution must be two positive whole numbers (width, height) [px], got {self.resolution!r}")
        focal = _numbers("focalpixel", self.focalpixel, 2)
        if min(focal) <= 0:
            raise ValueError(f"focalpixel must be two positive numbers (fx, fy) [px], got {self.focalpixel!r}")
        object.__setattr__(self, "pos", _numbers("pos", self.pos, 3))
        object.__setattr__(self, "quat_wxyz", quat)
        object.__setattr__(self, "resolution", tuple(int(r) for r in resolution))
        object.__setattr__(self, "focalpixel", focal)
        object.__setattr__(self, "principalpixel", _numbers("principalpixel", self.principalpixel, 2))

    @classmethod
    def from_opencv(cls, T_parent_camera: np.ndarray, K: np.ndarray, width: int, height: int) -> CameraDescription:
        """The description of an OpenCV camera.

        Args:
            T_parent_camera: 4x4 pose of the OpenCV optical frame (x right, y down, z forward) in the parent
                frame [m].
            K: 3x3 camera matrix [px].
            width, height: image size [px].
        """
        T = np.asarray(T_parent_camera, float)
        if T.shape != (4, 4) or not np.allclose(T[3], [0, 0, 0, 1]):
            raise ValueError(f"T_parent_camera must be a 4x4 rigid transform, got {T.tolist()}")
        K = np.asarray(K, float)
        if K.shape != (3, 3):
            raise ValueError(f"K must be 3x3, got shape {K.shape}")
        R_mujoco = check_rotation(T[:3, :3], "T_parent_camera rotation") @ OPENCV_TO_MUJOCO
        fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
        return cls(pos=tuple(T[:3, 3]), quat_wxyz=tuple(matrix_to_quat_wxyz(R_mujoco)), resolution=(width, height),
                   focalpixel=(fx, fy), principalpixel=((width - 1) / 2 - cx, (height - 1) / 2 - cy))

    @property
    def T_parent_camera(self) -> np.ndarray:
        """4x4 pose of the OpenCV optical frame in the parent frame [m] (inverse of `from_opencv`)."""
        T = np.eye(4)
        T[:3, :3] = quat_wxyz_to_matrix(self.quat_wxyz) @ OPENCV_TO_MUJOCO
        T[:3, 3] = self.pos
        return T

    @property
    def K(self) -> np.ndarray:
        """3x3 OpenCV camera matrix [px]."""
        (w, h), (fx, fy), (px, py) = self.resolution, self.focalpixel, self.principalpixel
        return np.array([[fx, 0.0, (w - 1) / 2 - px], [0.0, fy, (h - 1) / 2 - py], [0.0, 0.0, 1.0]])

    @property
    def xyaxes(self) -> tuple[float, ...]:
        """The orientation as MJCF `xyaxes`: the MuJoCo camera's x then y axis in the parent frame."""
        R = quat_wxyz_to_matrix(self.quat_wxyz)
        return tuple(float(x) for x in np.concatenate([R[:, 0], R[:, 1]]))

    @property
    def sensorsize(self) -> tuple[float, float]:
        """Sensor (width, height) [m] at `PIXEL_PITCH_M` per pixel."""
        return self.resolution[0] * PIXEL_PITCH_M, self.resolution[1] * PIXEL_PITCH_M

    @property
    def fovy_deg(self) -> float:
        """Vertical field of view [deg], for code that can set only fovy (it ignores an off-centre principal
        point and fx != fy)."""
        return math.degrees(2 * math.atan2(self.resolution[1] / 2, self.focalpixel[1]))

    def mjcf_attributes(self) -> dict[str, Any]:
        """Keyword arguments for `body.add("camera", name=..., **attrs)` in dm_control.mjcf (or MjSpec).

        Uses `quat` (not `xyaxes`) and the explicit intrinsics (not `fovy`); `mode` is "fixed".
        """
        return {"mode": "fixed", "pos": list(self.pos), "quat": list(self.quat_wxyz),
                "resolution": list(self.resolution), "focalpixel": list(self.focalpixel),
                "principalpixel": list(self.principalpixel), "sensorsize": list(self.sensorsize)}

    def mjcf_xml(self, name: str = "calibrated") -> str:
        """The `<camera .../>` element as an MJCF string."""
        attributes = {"name": name, **self.mjcf_attributes()}
        return "<camera " + " ".join(f'{k}="{_mjcf_value(v)}"' for k, v in attributes.items()) + "/>"

    def to_dict(self) -> dict[str, Any]:
        """The fields as plain lists, the content of a camera file (without `format`)."""
        return {"parent_frame": "base", **{name: list(getattr(self, name)) for name in _FIELDS}}

    @classmethod
    def from_dict(cls, data: Any) -> CameraDescription:
        """Inverse of `to_dict`; keys other than the fields, `format`, `parent_frame` and `note` are refused.

        Raises:
            ValueError: a field is missing, unknown or bad (the message names it and the value).
        """
        if not isinstance(data, dict):
            raise ValueError(f"a camera description must be a mapping with {', '.join(_FIELDS)}; got {data!r}")
        missing = [k for k in _FIELDS if k not in data]
        unknown = sorted(set(data) - {*_FIELDS, "format", "parent_frame", "note"})
        if missing or unknown:
            raise ValueError(f"camera description: missing {missing}, unknown {unknown}; expected {list(_FIELDS)}")
        if data.get("format", FILE_FORMAT) != FILE_FORMAT:
            raise ValueError(f"camera description: format {data['format']!r} is not {FILE_FORMAT!r}")
        if data.get("parent_frame", "base") != "base":
            raise ValueError(f"camera description: parent_frame {data['parent_frame']!r} is not 'base'")
        return cls(**{name: data[name] for name in _FIELDS})

    def save(self, path: str | Path) -> Path:
        """Write the description as a JSON camera file (atomically); returns the path."""
        content = {"format": FILE_FORMAT, **self.to_dict(),
                   "note": "MuJoCo camera convention (looks along -z, y up) in the robot base frame; "
                           "principalpixel = ((W-1)/2 - cx, (H-1)/2 - cy); renders are undistorted"}
        return write_text_atomic(path, json.dumps(content, indent=2) + "\n")

    @classmethod
    def load(cls, path: str | Path) -> CameraDescription:
        """Read a camera file written by `save` (or `zarm-calibrate fit`).

        Raises:
            FileNotFoundError: no such file.
            ValueError: not JSON, or a field is missing or bad (the message names the file and the field).
        """
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"camera file {str(path)!r} not found (zarm-calibrate fit writes twin_camera.json)")
        try:
            data = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise ValueError(f"{path}: not a JSON camera file ({exc})") from None
        try:
            return cls.from_dict(data)
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from None


def _mjcf_value(value: Any) -> str:
    if isinstance(value, (list, tuple)):
        return " ".join(_mjcf_value(x) for x in value)
    if isinstance(value, float):
        return repr(round(value, 12))
    return str(value)
