"""Corner detection per image: pupil-apriltags for AprilTags, OpenCV's CharucoDetector for ChArUco boards.

Detections are in OpenCV's pixel convention (centre of the top-left pixel at (0, 0)) on the raw, distorted
image; the solver projects through the lens distortion, so nothing is undistorted here. A view with too few
corners is returned with `ok = False` and the reason, never silently dropped.
"""

from __future__ import annotations

import atexit
from typing import NamedTuple

import numpy as np

from calibration.targets import AprilTagTarget, CharucoTarget, Target

PUPIL_PIXEL_OFFSET = 0.5
"""pupil-apriltags reports corners +0.5 px off OpenCV's convention; this is subtracted."""

MIN_CHARUCO_CORNERS = 6
"""Fewest ChArUco corners for a usable view."""


class Detection(NamedTuple):
    """Corners found in one image.

    Attributes:
        ok: whether the view is usable.
        reason: why not, when `ok` is False ("" otherwise).
        ids: (N,) corner ids (0..3 for an AprilTag, ChArUco corner ids for a board).
        image_points: (N, 2) pixel coordinates [px].
        object_points: (N, 3) matching target-frame points [m].
    """

    ok: bool
    reason: str
    ids: np.ndarray
    image_points: np.ndarray
    object_points: np.ndarray


_PUPIL_DETECTORS: dict[str, object] = {}


def _pupil_detector(family: str):
    """One shared pupil-apriltags detector per family, never destroyed.

    pupil-apriltags 1.0.4 frees the tag families before the detector in `Detector.__del__`, which corrupts the
    heap intermittently (aborts seen in about 1 process in 4 that creates and deletes detectors); so detectors
    are cached here and, at exit, their pointer is cleared so that `__del__` does nothing (the OS frees it).
    """
    if family not in _PUPIL_DETECTORS:
        import pupil_apriltags

        if not _PUPIL_DETECTORS:
            atexit.register(_forget_pupil_detectors)
        _PUPIL_DETECTORS[family] = pupil_apriltags.Detector(
            families=family, nthreads=1, quad_decimate=1.0, quad_sigma=0.0, refine_edges=1, decode_sharpening=0.25)
    return _PUPIL_DETECTORS[family]


def _forget_pupil_detectors() -> None:
    for detector in _PUPIL_DETECTORS.values():
        detector.tag_detector_ptr = None


def _failed(reason: str) -> Detection:
    return Detection(False, reason, np.zeros(0, int), np.zeros((0, 2)), np.zeros((0, 3)))


def to_gray(image: np.ndarray) -> np.ndarray:
    """uint8 grey image from a grey, BGR or BGRA image."""
    import cv2

    img = np.asarray(image)
    if img.dtype != np.uint8:
        raise ValueError(f"images must be 8-bit, got dtype {img.dtype}")
    if img.ndim == 3 and img.shape[2] == 3:
        return cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
    if img.ndim == 3 and img.shape[2] == 4:
        return cv2.cvtColor(img, cv2.COLOR_BGRA2GRAY)
    if img.ndim == 2:
        return img
    raise ValueError(f"unsupported image shape {img.shape}")


class Detector:
    """Detect the corners of one target in images.

    Args:
        target: the target to look for.
        K: 3x3 camera matrix [px], used by ChArUco corner interpolation.
        D: distortion (k1, k2, p1, p2, k3).
        min_corners: fewest corners for a usable view (default: 4 for a tag, `MIN_CHARUCO_CORNERS` for a board).
    """

    def __init__(self, target: Target, K: np.ndarray | None = None, D: np.ndarray | None = None,
                 min_corners: int | None = None) -> None:
        self.target = target
        if isinstance(target, AprilTagTarget):
            self.min_corners = 4 if min_corners is None else min_corners
            self._tag_detector = _pupil_detector(target.family)
        elif isinstance(target, CharucoTarget):
            import cv2

            self.min_corners = MIN_CHARUCO_CORNERS if min_corners is None else min_corners
            charuco_params = cv2.aruco.CharucoParameters()
            if K is not None:
                charuco_params.cameraMatrix = np.asarray(K, float)
                charuco_params.distCoeffs = np.asarray(D if D is not None else np.zeros(5), float).reshape(1, -1)
            detector_params = cv2.aruco.DetectorParameters()
            self._charuco_detector = cv2.aruco.CharucoDetector(target.cv_board(), charuco_params, detector_params)
        else:  # pragma: no cover - guarded by the Target union
            raise TypeError(f"unsupported target {target!r}")

    def detect(self, image: np.ndarray) -> Detection:
        """Corners of the target in one image (grey or BGR uint8)."""
        gray = to_gray(image)
        if isinstance(self.target, AprilTagTarget):
            return self._detect_tag(gray)
        return self._detect_charuco(gray)

    def _detect_tag(self, gray: np.ndarray) -> Detection:
        found = self._tag_detector.detect(gray)
        ours = [d for d in found if d.tag_id == self.target.id]
        if not ours:
            others = sorted(int(d.tag_id) for d in found)
            return _failed(f"tag {self.target.family} id {self.target.id} not found"
                           + (f" (found ids {others})" if others else ""))
        best = max(ours, key=lambda d: d.decision_margin)
        ids = np.arange(4)
        corners = np.asarray(best.corners, float) - PUPIL_PIXEL_OFFSET
        return Detection(True, "", ids, corners, self.target.object_points(ids))

    def _detect_charuco(self, gray: np.ndarray) -> Detection:
        corners, ids, _, marker_ids = self._charuco_detector.detectBoard(gray)
        n = 0 if ids is None else len(ids)
        if n < self.min_corners:
            markers = 0 if marker_ids is None else len(marker_ids)
            return _failed(f"only {n} ChArUco corners found (need {self.min_corners}; {markers} markers seen)")
        ids = np.asarray(ids, int).reshape(-1)
        obj = self.target.object_points(ids)
        spread = np.linalg.svd(obj[:, :2] - obj[:, :2].mean(axis=0), compute_uv=False)
        if spread[1] < 0.1 * spread[0]:
            return _failed(f"{n} ChArUco corners found but nearly collinear (one row or column): pose undetermined")
        return Detection(True, "", ids, np.asarray(corners, float).reshape(-1, 2), obj)
