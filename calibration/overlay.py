"""Overlay images for `zarm-calibrate detect`: detected corners and the target reprojected onto the image."""

from __future__ import annotations

import cv2
import numpy as np

from calibration.camera import CameraIntrinsics, project
from calibration.detection import Detection
from calibration.targets import Target
from calibration.transforms import transform_points


def draw_overlay(image: np.ndarray, detection: Detection, target: Target, camera: CameraIntrinsics,
                 T_camera_target: np.ndarray | None) -> np.ndarray:
    """BGR image with detected corners (green circles, ids), the target outline and axes reprojected from
    `T_camera_target` (red outline; x red, y green, z blue), and the drop reason if the view failed."""
    out = image.copy() if image.ndim == 3 else cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    for i, (u, v) in zip(detection.ids, detection.image_points):
        c = (round(u), round(v))
        cv2.circle(out, c, 4, (0, 220, 0), 1, cv2.LINE_AA)
        cv2.putText(out, str(int(i)), (c[0] + 4, c[1] - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 220, 0), 1)
    if T_camera_target is not None:
        P = target.object_points(np.arange(target.max_corners))
        uv = project(transform_points(T_camera_target, P), camera.K, camera.D)
        for u, v in uv:
            c = (round(u), round(v))
            cv2.drawMarker(out, c, (0, 0, 255), cv2.MARKER_CROSS, 6, 1)
        extent = float(np.abs(P[:, :2]).max())
        axes = np.array([[0, 0, 0], [extent, 0, 0], [0, extent, 0], [0, 0, extent]], float)
        a = project(transform_points(T_camera_target, axes), camera.K, camera.D).round().astype(int)
        for k, color in ((1, (0, 0, 255)), (2, (0, 200, 0)), (3, (255, 0, 0))):
            cv2.line(out, tuple(a[0]), tuple(a[k]), color, 2, cv2.LINE_AA)
    if not detection.ok:
        cv2.putText(out, detection.reason[:90], (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 255), 1, cv2.LINE_AA)
    return out
