"""Folder-level steps shared by the CLI and the tests: detect every image, then fit."""

from __future__ import annotations

from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from calibration.detection import Detection, Detector
from calibration.io import Dataset, PoseRow, flange_poses, read_dataset, read_image
from calibration.output import result_to_dict
from calibration.solver import FitOptions, FitResult, View, fit


class DetectedRow(NamedTuple):
    """A CSV row with its image's detection and flange pose."""

    row: PoseRow
    detection: Detection
    T_base_flange: np.ndarray


def detect_dataset(dataset: Dataset) -> list[DetectedRow]:
    """Detect the target in every listed image (errors name an unreadable image)."""
    detector = Detector(dataset.target, dataset.camera.K, dataset.camera.D)
    poses = flange_poses(dataset)
    out = []
    for row, T in zip(dataset.rows, poses):
        image = read_image(dataset.image_path(row), dataset.camera, row.row)
        out.append(DetectedRow(row, detector.detect(image), T))
    return out


def calibrate(folder: str | Path, options: FitOptions | None = None) -> tuple[FitResult, dict[str, Any]]:
    """Read a dataset folder, detect, fit; returns the result and the calibration file content."""
    dataset = read_dataset(folder)
    detected = detect_dataset(dataset)
    views = [View(d.row.image, d.T_base_flange, d.detection.image_points, d.detection.object_points)
             for d in detected if d.detection.ok]
    dropped = [(d.row.image, d.detection.reason) for d in detected if not d.detection.ok]
    result = fit(views, dataset.camera, options, dropped=dropped)
    order = {d.row.image: i for i, d in enumerate(detected)}
    result.views.sort(key=lambda v: order.get(v.name, len(order)))  # back to the CSV's row order
    if dropped:
        result.warnings.insert(0, f"{len(dropped)} view(s) dropped at detection: "
                               + "; ".join(f"{n}: {r}" for n, r in dropped))
    return result, result_to_dict(result, dataset.camera, dataset.target, source=str(Path(folder).resolve()))
