"""The files `zarm-calibrate fit` writes: calibration.yaml, the same content as calibration.json, and the
twin's camera file (twin_camera.json, a `zarm_envs.twin.CameraDescription`). `calibration.load` reads them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from calibration.camera import CameraIntrinsics
from calibration.result import calibration_from_content
from calibration.targets import Target
from zarm_envs.atomic_write import write_text_atomic
from zarm_envs.rotations import matrix_to_quat_xyzw
from zarm_envs.twin import CameraDescription

FORMAT = "zarm-calibration/1"
CONVENTION = ("T_a_b maps points in frame b into frame a (p_a = T_a_b p_b). Frames: base = robot base (the "
              "controller's and the twin's base frame); flange = robot flange (attachment_site, z out of the "
              "flange); camera = OpenCV optical frame (x right, y down, z forward); target = the calibration "
              "target (centre, x right, y up on the printed face, z out of the face). Metres; quaternions "
              "are Hamilton, scalar last (x, y, z, w); angles in deg only where a key says _deg.")
CAMERA_FILE_NAME = "twin_camera.json"
"""The name of the twin's camera file, written beside calibration.yaml."""


def transform_dict(T: np.ndarray) -> dict[str, Any]:
    """`matrix` (4x4 list), `translation_m`, `quaternion_xyzw` of a transform."""
    return {"matrix": np.asarray(T, float).tolist(), "translation_m": T[:3, 3].tolist(),
            "quaternion_xyzw": matrix_to_quat_xyzw(T[:3, :3]).tolist()}


def camera_section(description: CameraDescription) -> dict[str, Any]:
    """The `mujoco_camera` mapping of calibration.yaml: the camera file's fields plus derived ones to read."""
    return {**description.to_dict(), "xyaxes": list(description.xyaxes), "sensorsize": list(description.sensorsize),
            "fovy_deg": description.fovy_deg,
            "note": "MuJoCo camera convention (looks along -z, y up); principalpixel = ((W-1)/2 - cx, (H-1)/2 - cy); "
                    f"renders are undistorted (D is not applied); the twin reads {CAMERA_FILE_NAME}"}


def result_to_dict(result, camera: CameraIntrinsics, target: Target, source: str = "") -> dict[str, Any]:
    """The calibration file content of a `FitResult` (plain lists and numbers)."""
    description = CameraDescription.from_opencv(result.T_base_camera, camera.K, camera.width, camera.height)

    def num(x: float) -> float | None:
        return None if not np.isfinite(x) else float(round(x, 6))

    return {
        "format": FORMAT,
        "convention": CONVENTION,
        "source": source,
        "camera": camera.to_dict(),
        "target": target.to_dict(),
        "T_base_camera": transform_dict(result.T_base_camera),
        "T_flange_target": transform_dict(result.T_flange_target),
        "expected_error_1sigma": {
            "camera_translation_mm": num(result.sigma_camera_mm),
            "camera_rotation_deg": num(result.sigma_camera_deg),
            "target_translation_mm": num(result.sigma_target_mm),
            "target_rotation_deg": num(result.sigma_target_deg),
            "robot_pose_noise_modelled": {"translation_mm": result.robot_noise[0] * 1e3,
                                          "rotation_deg": result.robot_noise[1]},
            "note": ("RMS of the 3-D error from the fit covariance (J^T J)^-1 s^2; "
                     + ("includes the modelled robot pose noise; " if any(result.robot_noise) else
                        "pixel noise only (robot pose noise not modelled: see --robot-noise-mm); ")
                     + "intrinsics errors come on top"),
        },
        "residuals": {
            "rms_px": num(result.rms_px),
            "max_px": num(result.max_px),
            "holdout_rms_px": num(result.holdout_rms_px),
            "views_used": result.views_used,
            "views_total": len(result.views),
            "closed_form_spread": {
                "translation_mm": num(result.closed_form_spread_mm),
                "rotation_deg": num(result.closed_form_spread_deg),
                "methods": {m: transform_dict(T)["translation_m"] for m, T in result.closed_form.items()},
                "initial_method": result.initial_method,
            },
        },
        "views": [{"image": v.name, "used": v.used, "reason": v.reason, "corners": v.corners,
                   "rms_px": num(v.rms_px), "max_px": num(v.max_px), "holdout_rms_px": num(v.holdout_rms_px)}
                  for v in result.views],
        "warnings": list(result.warnings),
        "mujoco_camera": camera_section(description),
    }


def write_calibration(path: str | Path, content: dict[str, Any], camera_path: str | Path | None = None
                      ) -> tuple[Path, Path, Path]:
    """Write `content` to `path` (YAML), beside it as JSON (same stem), and the twin's camera file.

    Args:
        path: the YAML file; its folder is created.
        content: the calibration file content (`result_to_dict`).
        camera_path: the camera file; default: `CAMERA_FILE_NAME` in `path`'s folder.

    Returns:
        The YAML, JSON and camera file paths.
    """
    path = Path(path)
    camera_path = path.with_name(CAMERA_FILE_NAME) if camera_path is None else Path(camera_path)
    description = calibration_from_content(content, path).camera_description()
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, "# zarm-calibrate result; frames and units: see 'convention'.\n"
                      + yaml.safe_dump(content, sort_keys=False, default_flow_style=None, width=120))
    json_path = write_text_atomic(path.with_suffix(".json"), json.dumps(content, indent=2))
    camera_path.parent.mkdir(parents=True, exist_ok=True)
    return path, json_path, description.save(camera_path)
