"""Camera-to-base (eye-to-hand) calibration for the Z-Arm twin.

A fixed camera sees a target (AprilTag or ChArUco board) on the robot flange at N robot poses; `fit` finds
T_base_camera (and T_flange_target) by a joint robust least-squares fit on corner reprojection error.
`load("calibration.yaml")` gives a `Calibration` with `T_base_camera`, `camera_to_base(points)` and
`camera_description()` for placing the twin's camera (`fit` also writes it as twin_camera.json).

Convention: T_a_b maps points in frame b into frame a; the camera frame is OpenCV optical (x right, y down,
z forward); metres, radians; quaternions scalar last (x, y, z, w) unless a name says wxyz.

`import calibration` needs numpy and PyYAML only; detection and fitting import OpenCV, SciPy and
pupil-apriltags on first use (the `calibration` extra).
"""

from __future__ import annotations

from typing import Any

from calibration.camera import CameraIntrinsics
from calibration.errors import CalibrationError, DatasetError, DegenerateDataError, SolverError, TargetError
from calibration.result import Calibration, load
from calibration.targets import AprilTagTarget, CharucoTarget, Target, target_from_dict

_LAZY = {
    "fit": "calibration.solver", "FitOptions": "calibration.solver", "FitResult": "calibration.solver",
    "View": "calibration.solver", "Detector": "calibration.detection", "Detection": "calibration.detection",
    "calibrate": "calibration.pipeline", "read_dataset": "calibration.io",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'calibration' has no attribute {name!r}")


__all__ = [
    "AprilTagTarget", "Calibration", "CalibrationError", "CameraIntrinsics", "CharucoTarget", "DatasetError",
    "DegenerateDataError", "Detection", "Detector", "FitOptions", "FitResult", "SolverError", "Target",
    "TargetError", "View", "calibrate", "fit", "load", "read_dataset", "target_from_dict",
]
