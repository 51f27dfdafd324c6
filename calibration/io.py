"""Dataset folders in, calibration files out, in exactly the formats of issue 5.

Input folder:
    camera.yaml       width, height [px]; K: 3x3 list; D: list of 5 (k1, k2, p1, p2, k3); OpenCV pixel convention
    target.yaml       type: apriltag (family, id, size_m) or type: charuco (squares: [nx, ny], square_m,
                      marker_m, dictionary)
    images/           PNG or JPEG
    robot_poses.csv   header image,x,y,z,qx,qy,qz,qw[,j1..j6]: T_base_flange in metres, Hamilton quaternion
                      scalar last; `image` relative to the folder; when the pose cells of a row are empty the
                      j1..j6 joint angles [rad] go through the twin's forward kinematics.

Output: `calibration.output` writes calibration.yaml, calibration.json and the twin's camera file.
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from dataclasses import dataclass
from io import StringIO
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from calibration.camera import CameraIntrinsics
from calibration.errors import CalibrationError, DatasetError
from calibration.targets import Target, target_from_dict
from calibration.transforms import make_T
from zarm_envs.atomic_write import write_bytes_atomic, write_text_atomic
from zarm_envs.rotations import matrix_to_quat_xyzw, quat_xyzw_to_matrix

POSE_COLUMNS = ("x", "y", "z", "qx", "qy", "qz", "qw")
JOINT_COLUMNS = tuple(f"j{i}" for i in range(1, 7))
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


def write_image(path: Path, image: np.ndarray) -> Path:
    """Write a BGR (or grey) uint8 image atomically, in the format of the path's suffix (.png, .jpg)."""
    import cv2

    ok, encoded = cv2.imencode(path.suffix, image)
    if not ok:
        raise ValueError(f"cannot encode an image of shape {image.shape} as {path.suffix!r} for {path}")
    return write_bytes_atomic(path, encoded.tobytes())


def flange_poses(dataset: Dataset, fk: Callable[[np.ndarray], np.ndarray] | None = None) -> list[np.ndarray]:
    """T_base_flange of every row: the pose columns, else forward kinematics of j1..j6 (twin MJCF by default)."""
    out = []
    for r in dataset.rows:
        if r.T_base_flange is not None:
            out.append(r.T_base_flange)
            continue
        if fk is None:
            from zarm_envs.twin import ForwardKinematics

            fk = ForwardKinematics().T_base_flange
        out.append(fk(r.q))
    return out


def write_dataset_files(folder: Path, camera: CameraIntrinsics, target: Target, rows: list[dict[str, Any]]) -> None:
    """Write camera.yaml, target.yaml and robot_poses.csv of an input folder (rows: image, T or q)."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, content in (("camera.yaml", camera.to_dict()), ("target.yaml", target.to_dict())):
        write_text_atomic(folder / name, yaml.safe_dump(content, sort_keys=False, default_flow_style=None))
    with StringIO(newline="") as f:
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
        write_text_atomic(folder / "robot_poses.csv", f.getvalue())
