"""The package's target frame, pinned against both detectors' corner orders on rendered images."""

import cv2
import numpy as np
import pytest

from calibration.camera import CameraIntrinsics
from calibration.detection import PUPIL_PIXEL_OFFSET, Detector, _pupil_detector
from calibration.errors import TargetError
from calibration.simulate import random_target_pose
from calibration.targets import AprilTagTarget, CharucoTarget, target_from_dict
from calibration.transforms import transform_points
from calibration.warp import render_target

from .conftest import BOARD, TAG

CAMERA = CameraIntrinsics.from_fov(640, 480, 600.0)


def _poses(target, n=8, seed=0):
    rng = np.random.default_rng(seed)
    return [random_target_pose(rng, target, CAMERA, (0.5, 0.8), 40.0) for _ in range(n)]


def test_tag_corner_order_matches_pupil_apriltags_with_half_pixel_correction():
    tex = TAG.texture()
    raw = _pupil_detector("tag36h11")  # shared: pupil-apriltags 1.0.4 can corrupt the heap when one is deleted
    for T in _poses(TAG):
        img = render_target(tex, T, CAMERA, noise_sigma=0.0)
        expected = CAMERA.project(transform_points(T, TAG.corner_points()))
        found = raw.detect(img)
        assert [d.tag_id for d in found] == [0]
        corners = found[0].corners
        # pupil-apriltags: bottom-left, bottom-right, top-right, top-left, +0.5 px off OpenCV's convention
        offset = (corners - expected).mean(axis=0)
        assert np.allclose(offset, PUPIL_PIXEL_OFFSET, atol=0.15), offset
        det = Detector(TAG).detect(img)
        assert det.ok and np.abs(det.image_points - expected).max() < 0.25


def test_opencv_apriltag_image_is_the_official_one_rotated_180_deg():
    """Our texture is OpenCV's marker rotated 180 deg; OpenCV's own detector then reports corners 2 places on."""
    tex = TAG.texture()
    aruco = cv2.aruco.ArucoDetector(cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11))
    T = _poses(TAG, 1)[0]
    img = render_target(tex, T, CAMERA, noise_sigma=0.0)
    corners, ids, _ = aruco.detectMarkers(img)
    assert ids is not None and ids.ravel().tolist() == [0]
    cv_corners = corners[0].reshape(4, 2)  # OpenCV: top-left, top-right, bottom-right, bottom-left of its image
    ours = CAMERA.project(transform_points(T, TAG.corner_points()))  # BL, BR, TR, TL of the official tag
    # OpenCV's top-left of its (rotated) marker is the official bottom-right, and so on
    assert np.abs(cv_corners - ours[[1, 0, 3, 2]]).max() < 1.0


def test_charuco_corner_ids_match_our_target_frame():
    tex = BOARD.texture()
    det = Detector(BOARD)
    for T in _poses(BOARD, 6, seed=1):
        img = render_target(tex, T, CAMERA, noise_sigma=0.0)
        d = det.detect(img)
        assert d.ok and len(d.ids) >= 10
        expected = CAMERA.project(transform_points(T, d.object_points))
        assert np.abs(d.image_points - expected).max() < 0.3


def test_charuco_object_points_agree_with_opencv_board_up_to_our_frame():
    cv_pts = np.asarray(BOARD.cv_board().getChessboardCorners(), float)
    nx, ny = BOARD.squares
    ours = BOARD.object_points(np.arange(BOARD.max_corners))
    # OpenCV's board frame: origin top-left, y down, z into the board; ours: centre, y up, z out of the face
    assert np.allclose(ours[:, 0], cv_pts[:, 0] - nx * BOARD.square_m / 2, atol=1e-6)
    assert np.allclose(ours[:, 1], ny * BOARD.square_m / 2 - cv_pts[:, 1], atol=1e-6)


def test_target_frame_is_right_handed_with_z_towards_the_viewer():
    p = TAG.corner_points()
    # BL -> BR is +x, BL -> TL is +y; a camera looking at the face sees them counter-clockwise in the target frame
    x, y = p[1] - p[0], p[3] - p[0]
    assert np.allclose(np.cross(x, y) / np.linalg.norm(np.cross(x, y)), [0, 0, 1])


def test_target_validation_lists_the_choices():
    with pytest.raises(TargetError, match="unknown dictionary 'DICT_9X9_7'; available: DICT_4X4_50"):
        CharucoTarget((5, 4), 0.04, 0.03, "DICT_9X9_7")
    with pytest.raises(TargetError, match="unknown AprilTag family 'tag99'; available: tag36h11"):
        AprilTagTarget("tag99", 0, 0.08)
    with pytest.raises(TargetError, match="marker_m must be positive and smaller than square_m"):
        CharucoTarget((5, 4), 0.04, 0.05, "DICT_4X4_50")
    with pytest.raises(TargetError, match="unknown target type 'board'; available: apriltag, charuco"):
        target_from_dict({"type": "board"})
    with pytest.raises(TargetError, match="missing size_m"):
        target_from_dict({"type": "apriltag", "family": "tag36h11", "id": 1})
    assert target_from_dict(BOARD.to_dict()) == BOARD
    assert target_from_dict(TAG.to_dict()) == TAG


@pytest.mark.parametrize("family", ["tag36h11", "tag25h9", "tag16h5"])
def test_every_supported_family_has_the_same_corner_convention(family):
    tag = AprilTagTarget(family, 3, 0.08)
    det = Detector(tag)
    for T in _poses(tag, 3, seed=2):
        d = det.detect(render_target(tag.texture(), T, CAMERA, noise_sigma=0.0))
        assert d.ok
        assert np.abs(d.image_points - CAMERA.project(transform_points(T, tag.corner_points()))).max() < 0.25
