"""A calibration file loaded for use: the fitted transforms, intrinsics and the twin's camera description.

Needs only numpy and PyYAML (no OpenCV), so calibrations load cheaply.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from calibration.errors import DatasetError
from calibration.transforms import check_transform, invert, transform_points
from zarm_envs.twin import CameraDescription


@dataclass(frozen=True)
class Calibration:
    """A fitted eye-to-hand calibration.

    Attributes:
        T_base_camera: camera (OpenCV optical frame) pose in the robot base frame; maps camera points into base.
        T_flange_target: target pose in the flange frame.
        K: 3x3 camera matrix [px].
        D: distortion (k1, k2, p1, p2, k3).
        width: image width [px].
        height: image height [px].
        expected_error: the file's `expected_error_1sigma` mapping (mm, deg).
        warnings: the fit's warnings.
        path: the file it came from.
    """

    T_base_camera: np.ndarray
    T_flange_target: np.ndarray
    K: np.ndarray
    D: np.ndarray
    width: int
    height: int
    expected_error: dict[str, Any] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()
    path: Path | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "T_base_camera", check_transform(self.T_base_camera, "T_base_camera"))
        object.__setattr__(self, "T_flange_target", check_transform(self.T_flange_target, "T_flange_target"))
        K = np.asarray(self.K, float)
        D = np.asarray(self.D, float).reshape(-1)
        if K.shape != (3, 3) or D.shape != (5,):
            raise ValueError(f"K must be 3x3 and D have 5 coefficients, got {K.shape} and {D.shape}")
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "D", D)

    @property
    def T_camera_base(self) -> np.ndarray:
        """Inverse of `T_base_camera`: maps base points into the camera frame."""
        return invert(self.T_base_camera)

    def camera_to_base(self, points_camera: np.ndarray) -> np.ndarray:
        """Map (N, 3) points from the camera's OpenCV optical frame into the robot base frame [m]."""
        p = np.asarray(points_camera, float)
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"points must be (N, 3), got shape {p.shape}")
        return transform_points(self.T_base_camera, p)

    def base_to_camera(self, points_base: np.ndarray) -> np.ndarray:
        """Map (N, 3) points from the base frame into the camera's OpenCV optical frame [m]."""
        p = np.asarray(points_base, float)
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"points must be (N, 3), got shape {p.shape}")
        return transform_points(self.T_camera_base, p)

    def camera_description(self, T_parent_base: np.ndarray | None = None) -> CameraDescription:
        """The twin's description of this camera: a MuJoCo `<camera>` with its pose and pinhole intrinsics.

        Args:
            T_parent_base: pose of the robot base in the frame of the body the camera is added to; default
                identity (add the camera to the robot's base body, or to the world when the base is at the
                world origin).

        Returns:
            A `CameraDescription`; `.mjcf_attributes()` gives the keyword arguments of the MJCF `<camera>`,
            `.save(path)` writes the camera file `ZArmEnv(camera=path)` reads.
        """
        T = self.T_base_camera
        if T_parent_base is not None:
            T = check_transform(T_parent_base, "T_parent_base") @ T
        return CameraDescription.from_opencv(T, self.K, self.width, self.height)


def load(path: str | Path) -> Calibration:
    """Load a `calibration.yaml` (or `.json`) written by `zarm-calibrate fit`.

    Raises:
        DatasetError: the file is missing, unreadable or lacks a field (the message names it).
    """
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: file not found")
    try:
        text = path.read_text()
        data = json.loads(text) if path.suffix.lower() == ".json" else yaml.safe_load(text)
    except (yaml.YAMLError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise DatasetError(f"{path}: cannot be parsed ({exc})") from None
    return calibration_from_content(data, path)


def calibration_from_content(data: Any, path: Path | None = None) -> Calibration:
    """A `Calibration` from the parsed content of a calibration file (`path`, if given, names it in errors).

    Raises:
        DatasetError: a field is missing or malformed.
    """
    where = "calibration content" if path is None else path
    try:
        cam = data["camera"]
        return Calibration(
            T_base_camera=np.asarray(data["T_base_camera"]["matrix"], float),
            T_flange_target=np.asarray(data["T_flange_target"]["matrix"], float),
            K=np.asarray(cam["K"], float), D=np.asarray(cam["D"], float),
            width=int(cam["width"]), height=int(cam["height"]),
            expected_error=dict(data.get("expected_error_1sigma") or {}),
            warnings=tuple(data.get("warnings") or ()), path=path)
    except (KeyError, TypeError) as exc:
        raise DatasetError(f"{where}: not a calibration file (missing or malformed {exc})") from None
    except ValueError as exc:
        raise DatasetError(f"{where}: {exc}") from None
