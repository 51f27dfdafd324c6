import numpy as np

from calibration.camera import CameraIntrinsics
from calibration.detection import Detector
from calibration.simulate import random_target_pose
from calibration.solver import View, solve_pnp
from calibration.targets import AprilTagTarget
from calibration.transforms import transform_error, transform_points
from calibration.warp import render_target

from .conftest import BOARD, TAG

DISTORTED = CameraIntrinsics(640, 480, np.array([[605.0, 0, 318.2], [0, 598.0, 243.9], [0, 0, 1]]),
                             np.array([-0.12, 0.08, 0.001, -0.0015, 0.0]))


def test_views_without_the_target_are_dropped_with_a_reason():
    blank = np.full((480, 640), 120, np.uint8)
    d = Detector(TAG).detect(blank)
    assert not d.ok and d.reason == "tag tag36h11 id 0 not found"
    d = Detector(BOARD).detect(blank)
    assert not d.ok and d.reason == "only 0 ChArUco corners found (need 6; 0 markers seen)"


def test_wrong_tag_id_is_named():
    rng = np.random.default_rng(0)
    T = random_target_pose(rng, TAG, DISTORTED, (0.6, 0.8), 30.0)
    img = render_target(AprilTagTarget("tag36h11", 7, 0.08).texture(), T, DISTORTED, rng=rng)
    d = Detector(TAG).detect(img)
    assert not d.ok and d.reason == "tag tag36h11 id 0 not found (found ids [7])"


def test_board_mostly_outside_the_image_is_dropped_with_the_corner_count():
    from calibration.transforms import make_T

    z = 0.75
    T = make_T(np.diag([1.0, -1.0, -1.0]), z * np.linalg.solve(DISTORTED.K, [655.0, 240.0, 1.0]))
    d = Detector(BOARD, DISTORTED.K, DISTORTED.D).detect(render_target(BOARD.texture(), T, DISTORTED))
    assert not d.ok and d.reason.startswith("only ") and "ChArUco corners found (need 6;" in d.reason


def test_lens_distortion_is_handled_by_detection_and_pnp():
    """Corners are found on the distorted image and PnP through D recovers the true pose."""
    rng = np.random.default_rng(2)
    for target, tol_mm in ((TAG, 3.0), (BOARD, 2.0)):
        det = Detector(target, DISTORTED.K, DISTORTED.D)
        for _ in range(4):
            T = random_target_pose(rng, target, DISTORTED, (0.6, 0.9), 35.0)
            d = det.detect(render_target(target.texture(), T, DISTORTED, rng=rng))
            assert d.ok
            expected = DISTORTED.project(transform_points(T, d.object_points))
            assert np.abs(d.image_points - expected).max() < 0.5
            est = solve_pnp(View("v", np.eye(4), d.image_points, d.object_points), DISTORTED)
            assert transform_error(est, T)[0] * 1e3 < tol_mm
