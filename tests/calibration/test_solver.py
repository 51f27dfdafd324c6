"""Solver accuracy on seeded synthetic data, closed-form directions, degenerate data, outliers."""

import numpy as np
import pytest

from calibration.camera import CameraIntrinsics
from calibration.closed_form import ALL_METHODS, closed_form
from calibration.errors import DegenerateDataError
from calibration.simulate import DEFAULT_CAMERA, corner_views, random_scenario
from calibration.solver import FitOptions, View, fit, solve_pnp
from calibration.transforms import make_T, transform_error
from zarm_envs.rotations import rotvec_to_matrix

from .conftest import BOARD, TAG

DISTORTED = CameraIntrinsics(640, 480, np.array([[605.0, 0, 318.2], [0, 598.0, 243.9], [0, 0, 1]]),
                             np.array([-0.12, 0.08, 0.001, -0.0015, 0.0]))
N_TRIALS = 50


def _errors(result, scenario):
    e_cam = transform_error(result.T_base_camera, scenario.T_base_camera)
    e_tgt = transform_error(result.T_flange_target, scenario.T_flange_target)
    return e_cam[0], e_cam[1], e_tgt[0], e_tgt[1]


@pytest.mark.parametrize("target", [TAG, BOARD], ids=["tag", "board"])
@pytest.mark.parametrize("camera", [DEFAULT_CAMERA, DISTORTED], ids=["pinhole", "distorted"])
def test_noise_free_data_is_recovered_exactly(target, camera):
    rng = np.random.default_rng(7)
    scenario = random_scenario(rng, target, camera)
    result = fit(corner_views(rng, scenario, target, camera, noise_px=0.0), camera)
    t_cam, r_cam, t_tgt, r_tgt = _errors(result, scenario)
    assert max(t_cam, t_tgt) < 1e-6 and max(r_cam, r_tgt) < 1e-6
    assert result.rms_px < 1e-6 and result.warnings == []


def test_eye_to_hand_inversion_of_every_closed_form_is_right():
    """On noise-free data every OpenCV method, called the eye-to-hand way, returns the true transforms."""
    rng = np.random.default_rng(3)
    scenario = random_scenario(rng, BOARD)
    views = corner_views(rng, scenario, BOARD, noise_px=0.0)
    T_ct = [solve_pnp(v, DEFAULT_CAMERA) for v in views]
    for method in ALL_METHODS:
        T_bc, T_ft = closed_form(method, [v.T_base_flange for v in views], T_ct)
        assert transform_error(T_bc, scenario.T_base_camera)[0] < 1e-6, method
        assert transform_error(T_ft, scenario.T_flange_target)[0] < 1e-6, method
        assert transform_error(T_ft, scenario.T_flange_target)[1] < 1e-6, method


def _trials(target, pose_noise_m=0.0, pose_noise_rad=0.0, n=N_TRIALS):
    errs, sigmas = [], []
    for seed in range(n):
        rng = np.random.default_rng(1000 + seed)
        scenario = random_scenario(rng, target, n_views=15, distance_m=0.9)
        views = corner_views(rng, scenario, target, noise_px=0.5, pose_noise_m=pose_noise_m,
                             pose_noise_rad=pose_noise_rad)
        result = fit(views, DEFAULT_CAMERA, FitOptions(holdout=False))
        t, r, _, _ = _errors(result, scenario)
        errs.append((t * 1e3, np.degrees(r)))
        sigmas.append(result.sigma_camera_mm)
    return np.asarray(errs), np.asarray(sigmas)


def test_board_trials_meet_the_accuracy_targets():
    """50 seeded trials, 15 views, 0.5 px, camera ~0.9 m, 640x480, f = 600, 12-corner board."""
    errs, sigmas = _trials(BOARD)
    median, p95 = np.median(errs, axis=0), np.percentile(errs, 95, axis=0)
    assert BOARD.max_corners >= 12
    assert median[0] <= 1.0 and median[1] <= 0.1, median
    assert p95[0] <= 2.0 and p95[1] <= 0.2, p95
    # the covariance-based 1-sigma (RMS) predicts the real RMS error within a factor 1.5
    assert 1 / 1.5 < np.sqrt(np.mean(errs[:, 0] ** 2)) / np.sqrt(np.mean(sigmas**2)) < 1.5


def test_single_tag_trials_meet_the_accuracy_targets():
    errs, sigmas = _trials(TAG)
    p95 = np.percentile(errs, 95, axis=0)
    assert p95[0] <= 3.0 and p95[1] <= 0.25, p95
    assert 1 / 1.5 < np.sqrt(np.mean(errs[:, 0] ** 2)) / np.sqrt(np.mean(sigmas**2)) < 1.5


def test_board_trials_with_robot_pose_noise():
    errs, _ = _trials(BOARD, pose_noise_m=0.5e-3, pose_noise_rad=np.radians(0.05))
    p95 = np.percentile(errs, 95, axis=0)
    assert p95[0] <= 5.0 and p95[1] <= 0.35, p95


def _translation_only_views(n):
    rng = np.random.default_rng(5)
    scenario = random_scenario(rng, BOARD, n_views=1)
    T0 = scenario.T_base_flange[0]
    scenario = scenario._replace(T_base_flange=np.asarray(
        [make_T(T0[:3, :3], T0[:3, 3] + rng.uniform(-0.05, 0.05, 3)) for _ in range(n)]))
    return corner_views(rng, scenario, BOARD, noise_px=0.5)


def test_three_views_are_refused():
    with pytest.raises(DegenerateDataError, match=r"only 3 usable views \(need at least 6\)"):
        fit(_translation_only_views(3), DEFAULT_CAMERA)


def test_pure_translations_are_warned_never_silent():
    result = fit(_translation_only_views(10), DEFAULT_CAMERA, FitOptions(holdout=False))
    assert any(w.startswith("low rotation diversity: the largest rotation between two flange poses is 0.0 deg")
               for w in result.warnings), result.warnings
    assert any(w.startswith("large expected error") for w in result.warnings), result.warnings


def test_rotations_about_one_axis_are_warned():
    rng = np.random.default_rng(8)
    scenario = random_scenario(rng, BOARD, n_views=1)
    T0 = scenario.T_base_flange[0]
    spun = [T0 @ make_T(rotvec_to_matrix([0, 0, a]), [0, 0, 0]) for a in np.radians(np.linspace(-60, 60, 8))]
    views = corner_views(rng, scenario._replace(T_base_flange=np.asarray(spun)), BOARD, noise_px=0.5)
    result = fit(views, DEFAULT_CAMERA, FitOptions(holdout=False))
    assert any(w.startswith("rotation axes nearly parallel") for w in result.warnings), result.warnings


def test_an_outlier_view_is_rejected_and_the_fit_redone():
    rng = np.random.default_rng(11)
    scenario = random_scenario(rng, BOARD)
    views = corner_views(rng, scenario, BOARD, noise_px=0.5)
    T_bad = views[4].T_base_flange.copy()
    T_bad[:3, 3] += [0.02, 0.0, 0.0]  # a robot pose recorded 2 cm off
    views[4] = View(views[4].name, T_bad, views[4].image_points, views[4].object_points)
    result = fit(views, DEFAULT_CAMERA)
    assert [v.name for v in result.views if not v.used] == ["view04"]
    assert result.views[4].reason.startswith("outlier: reprojection RMS")
    assert result.views_used == 14 and any("outlier view(s) rejected: view04" in w for w in result.warnings)
    assert transform_error(result.T_base_camera, scenario.T_base_camera)[0] < 3e-3
    assert np.isfinite(result.holdout_rms_px) and result.holdout_rms_px > result.rms_px * 0.9


def test_report_fields():
    rng = np.random.default_rng(12)
    scenario = random_scenario(rng, TAG)
    result = fit(corner_views(rng, scenario, TAG, noise_px=0.5), DEFAULT_CAMERA)
    assert result.initial_method in ("PARK", "HORAUD", "SHAH")
    assert set(result.closed_form) == {"PARK", "HORAUD", "SHAH"}
    assert result.closed_form_spread_mm > 0 and result.views_used == 15
    assert 0.3 < result.rms_px < 1.0 and result.holdout_rms_px > result.rms_px
    assert all(np.isfinite(v.holdout_rms_px) for v in result.views)
    assert result.covariance.shape == (12, 12)


def test_modelling_robot_pose_noise_improves_accuracy_and_makes_the_expected_error_honest():
    plain, plain_sigma = _trials(BOARD, 0.5e-3, np.radians(0.05), n=30)
    errs, sigmas = [], []
    for seed in range(30):
        rng = np.random.default_rng(1000 + seed)
        scenario = random_scenario(rng, BOARD, n_views=15, distance_m=0.9)
        views = corner_views(rng, scenario, BOARD, noise_px=0.5, pose_noise_m=0.5e-3, pose_noise_rad=np.radians(0.05))
        result = fit(views, DEFAULT_CAMERA, FitOptions(holdout=False, robot_sigma_m=0.5e-3, robot_sigma_deg=0.05))
        errs.append(transform_error(result.T_base_camera, scenario.T_base_camera)[0] * 1e3)
        sigmas.append(result.sigma_camera_mm)
    errs, sigmas = np.asarray(errs), np.asarray(sigmas)
    assert np.median(errs) < 0.9 * np.median(plain[:, 0])
    rms = np.sqrt(np.mean(errs**2))
    # pixel-only covariance underestimates the error under robot noise; the modelled one predicts it
    assert np.sqrt(np.mean(plain_sigma**2)) < 0.7 * np.sqrt(np.mean(plain[:, 0] ** 2))
    assert 1 / 1.4 < rms / np.sqrt(np.mean(sigmas**2)) < 1.4


def test_pose_noise_model_is_exact_on_noise_free_data():
    rng = np.random.default_rng(21)
    scenario = random_scenario(rng, BOARD, DISTORTED)
    views = corner_views(rng, scenario, BOARD, DISTORTED, noise_px=0.0)
    result = fit(views, DISTORTED, FitOptions(robot_sigma_m=0.5e-3, robot_sigma_deg=0.05))
    t, r, t2, r2 = _errors(result, scenario)
    assert max(t, t2) < 1e-6 and max(r, r2) < 1e-6
    assert result.robot_noise == (0.5e-3, 0.05)
