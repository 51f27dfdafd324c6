"""Dataset folders in, calibration files out, in exactly the formats of issue 5.

Input folder:
    camera.yaml       width, height [px]; K: 3x3 list; D: list of 5 (k1, k2, p1, p2, k3); OpenCV pixel convention
    target.yaml       type: apriltag (family, id, size_m) or type: charuco (squares: [nx, ny], square_m,
                      marker_m, dictionary)
    images/           PNG or JPEG
    robot_poses.csv   header image,x,y,z,qx,qy,qz,qw[,j1..j6]: T_base_flange in metres, Hamilton quaternion
                      scalar last; `image` relative to the folder; when the pose cells of a row are empty the
                      j1..j6 joint angles [rad] go through the twin's forward kinematics.

Output: `calibration.yaml` and the same content as `calibration.json` (see `result_to_dict`).
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from calibration.camera import CameraIntrinsics
from calibration.errors import CalibrationError, DatasetError
from calibration.mujoco_camera import mujoco_camera
from calibration.targets import Target, target_from_dict
from calibration.transforms import make_T, matrix_to_quat_xyzw, quat_xyzw_to_matrix

POSE_COLUMNS = ("x", "y", "z", "qx", "qy", "qz", "qw")
JOINT_COLUMNS = tuple(f"j{i}" for i in range(1, 7))
FORMAT = "zarm-calibration/1"
CONVENTION = ("T_a_b maps points in frame b into frame a (p_a = T_a_b p_b). Frames: base = robot base (the "
              "controller's and the twin's base frame); flange = robot flange (attachment_site, z out of the "
              "flange); camera = OpenCV optical frame (x right, y down, z forward); target = the calibration "
              "target (centre, x right, y up on the printed face, z out of the face). Metres; quaternions "
              "are Hamilton, scalar last (x, y, z, w); angles in deg only where a key says _deg.")


@dataclass(frozen=True)
class PoseRow:
    """One row of robot_poses.csv.

    Attributes:
        row: 1-based data row number (the header is row 0).
        image: image path relative to the folder, as written.
        T_base_flange: flange pose, or None when the row gives joint angles only.
        q: joint angles j1..j6 [rad], or None.
    """

    row: int
    image: str
    T_base_flange: np.ndarray | None
    q: np.ndarray | None


@dataclass(frozen=True)
class Dataset:
    """A calibration input folder, validated (images are checked to exist, not yet read)."""

    folder: Path
    camera: CameraIntrinsics
    target: Target
    rows: list[PoseRow]

    def image_path(self, row: PoseRow) -> Path:
        """Absolute path of a row's image."""
        return self.folder / row.image


def _read_yaml(path: Path) -> Any:
    if not path.is_file():
        raise DatasetError(f"{path}: file not found")
    try:
        return yaml.safe_load(path.read_text())
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise DatasetError(f"{path}: not valid YAML ({exc})") from None


def read_camera(path: str | Path) -> CameraIntrinsics:
    """Intrinsics from a camera.yaml; `DatasetError` names the file and the bad key."""
    path = Path(path)
    data = _read_yaml(path)
    if not isinstance(data, dict):
        raise DatasetError(f"{path}: expected a mapping with width, height, K, D")
    missing = [k for k in ("width", "height", "K", "D") if k not in data]
    if missing:
        raise DatasetError(f"{path}: missing {', '.join(missing)}")
    try:
        K = np.asarray(data["K"], float)
        D = np.asarray(data["D"], float)
    except (TypeError, ValueError):
        raise DatasetError(f"{path}: K and D must be lists of numbers") from None
    if K.shape != (3, 3):
        raise DatasetError(f"{path}: K must be a 3x3 list, got shape {K.shape}")
    if D.shape != (5,):
        raise DatasetError(f"{path}: D must be a list of 5 numbers (k1, k2, p1, p2, k3), got shape {D.shape}")
    try:
        return CameraIntrinsics(int(data["width"]), int(data["height"]), K, D)
    except (TypeError, ValueError) as exc:
        raise DatasetError(f"{path}: {exc}") from None


def read_target(path: str | Path) -> Target:
    """Target from a target.yaml; errors (a `TargetError`) name the file."""
    path = Path(path)
    try:
        return target_from_dict(_read_yaml(path))
    except CalibrationError as exc:
        if str(exc).startswith(str(path)):
            raise
        raise type(exc)(f"{path}: {exc}") from None


def read_poses(path: str | Path) -> list[PoseRow]:
    """Rows of a robot_poses.csv; `DatasetError` names the file, the row and the column."""
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: file not found")
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        header = [h.strip() for h in (reader.fieldnames or [])]
        missing = [c for c in ("image", *POSE_COLUMNS) if c not in header]
        if missing:
            raise DatasetError(f"{path}: header must be image,x,y,z,qx,qy,qz,qw[,j1,...,j6]; missing {', '.join(missing)}")
        has_joints = all(j in header for j in JOINT_COLUMNS)
        rows = []
        for n, raw in enumerate(reader, start=1):
            rec = {k.strip(): (v or "").strip() for k, v in raw.items() if k is not None}
            rows.append(_parse_row(path, n, rec, has_joints))
    if not rows:
        raise DatasetError(f"{path}: no data rows")
    return rows


def _numbers(path: Path, n: int, rec: dict[str, str], cols: tuple[str, ...]) -> np.ndarray:
    try:
        vals = np.array([float(rec[c]) for c in cols])
    except ValueError:
        bad = next(c for c in cols if not _is_float(rec[c]))
        raise DatasetError(f"{path}: row {n}: column {bad} is not a number: {rec[bad]!r}") from None
    if not np.all(np.isfinite(vals)):
        raise DatasetError(f"{path}: row {n}: non-finite value in {', '.join(cols)}")
    return vals


def _is_float(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _parse_row(path: Path, n: int, rec: dict[str, str], has_joints: bool) -> PoseRow:
    image = rec.get("image", "")
    if not image:
        raise DatasetError(f"{path}: row {n} has no image name")
    filled = [c for c in POSE_COLUMNS if rec.get(c, "")]
    T = q = None
    if filled and len(filled) < len(POSE_COLUMNS):
        empty = [c for c in POSE_COLUMNS if c not in filled]
        raise DatasetError(f"{path}: row {n} ({image}): pose columns partly empty ({', '.join(empty)})")
    if filled:
        v = _numbers(path, n, rec, POSE_COLUMNS)
        try:
            T = make_T(quat_xyzw_to_matrix(v[3:]), v[:3])
        except ValueError as exc:
            raise DatasetError(f"{path}: row {n} ({image}): {exc}") from None
    if has_joints and any(rec.get(j, "") for j in JOINT_COLUMNS):
        q = _numbers(path, n, rec, JOINT_COLUMNS)
    if T is None and q is None:
        raise DatasetError(f"{path}: row {n} ({image}): neither a pose (x..qw) nor joint angles (j1..j6)")
    return PoseRow(n, image, T, q)


def read_dataset(folder: str | Path) -> Dataset:
    """Read and validate an input folder (every listed image must exist)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise DatasetError(f"{folder}: not a folder")
    camera = read_camera(folder / "camera.yaml")
    target = read_target(folder / "target.yaml")
    rows = read_poses(folder / "robot_poses.csv")
    for r in rows:
        if not (folder / r.image).is_file():
            raise DatasetError(f"{folder / 'robot_poses.csv'}: row {r.row}: image {r.image!r} not found "
                               f"(looked for {folder / r.image})")
    return Dataset(folder, camera, target, rows)


def read_image(path: Path, camera: CameraIntrinsics, row: int | None = None) -> np.ndarray:
    """Read an image as BGR uint8 and check its size against camera.yaml."""
    import cv2

    where = f" (row {row} of robot_poses.csv)" if row is not None else ""
    if not path.is_file():
        raise DatasetError(f"{path}: image not found{where}")
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise DatasetError(f"{path}: cannot be read as an image{where}")
    h, w = image.shape[:2]
    if (w, h) != (camera.width, camera.height):
        raise DatasetError(f"{path}: image is {w}x{h} but camera.yaml says {camera.width}x{camera.height}{where}")
    return image


def flange_poses(dataset: Dataset, fk: Callable[[np.ndarray], np.ndarray] | None = None) -> list[np.ndarray]:
    """T_base_flange of every row: the pose columns, else forward kinematics of j1..j6 (twin MJCF by default)."""
    out = []
    for r in dataset.rows:
        if r.T_base_flange is not None:
            out.append(r.T_base_flange)
            continue
        if fk is None:
            from calibration.kinematics import ForwardKinematics

            fk = ForwardKinematics().T_base_flange
        out.append(fk(r.q))
    return out


def transform_dict(T: np.ndarray) -> dict[str, Any]:
    """`matrix` (4x4 list), `translation_m`, `quaternion_xyzw` of a transform."""
    return {"matrix": np.asarray(T, float).tolist(), "translation_m": T[:3, 3].tolist(),
            "quaternion_xyzw": matrix_to_quat_xyzw(T[:3, :3]).tolist()}


def result_to_dict(result, camera: CameraIntrinsics, target: Target, source: str = "") -> dict[str, Any]:
    """The calibration file content of a `FitResult` (plain lists and numbers)."""
    cam = mujoco_camera(result.T_base_camera, camera.K, camera.width, camera.height)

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
        "mujoco_camera": {
            "parent_frame": "base",
            "pos": list(cam.pos), "quat_wxyz": list(cam.quat), "xyaxes": list(cam.xyaxes),
            "resolution": list(cam.resolution), "focalpixel": list(cam.focalpixel),
            "principalpixel": list(cam.principalpixel), "sensorsize": list(cam.sensorsize), "fovy_deg": cam.fovy,
            "note": "MuJoCo camera convention (looks along -z, y up); principalpixel = ((W-1)/2 - cx, (H-1)/2 - cy); "
                    "renders are undistorted (D is not applied)",
        },
    }


def write_calibration(path: str | Path, content: dict[str, Any]) -> tuple[Path, Path]:
    """Write `content` to `path` (YAML) and beside it as JSON (same stem). Returns both paths."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("# zarm-calibrate result; frames and units: see 'convention'.\n"
                    + yaml.safe_dump(content, sort_keys=False, default_flow_style=None, width=120))
    json_path = path.with_suffix(".json")
    json_path.write_text(json.dumps(content, indent=2))
    return path, json_path


def write_dataset_files(folder: Path, camera: CameraIntrinsics, target: Target, rows: list[dict[str, Any]]) -> None:
    """Write camera.yaml, target.yaml and robot_poses.csv of an input folder (rows: image, T or q)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "camera.yaml").write_text(yaml.safe_dump(camera.to_dict(), sort_keys=False, default_flow_style=None))
    (folder / "target.yaml").write_text(yaml.safe_dump(target.to_dict(), sort_keys=False, default_flow_style=None))
    with (folder / "robot_poses.csv").open("w", newline="") as f:
        w = csv.writer(f)
        with_joints = any(r.get("q") is not None for r in rows)
        w.writerow(["image", *POSE_COLUMNS, *(JOINT_COLUMNS if with_joints else ())])
        for r in rows:
            T = r.get("T_base_flange")
            pose = [] if T is None else [*T[:3, 3], *matrix_to_quat_xyzw(T[:3, :3])]
            pose_cells = [repr(float(x)) for x in pose] if pose else [""] * len(POSE_COLUMNS)
            q = r.get("q")
            joint_cells = [repr(float(x)) for x in q] if q is not None else ([""] * 6 if with_joints else [])
            w.writerow([r["image"], *pose_cells, *joint_cells])
