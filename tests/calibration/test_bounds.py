"""Cramer-Rao bound of the calibration model, and the documented view plan."""

import numpy as np
import pytest

from calibration.bounds import camera_error_samples, crlb_covariance
from calibration.diagnostics import rotation_diversity
from calibration.kinematics import solve_flange_ik
from calibration.problem import ReprojectionProblem
from calibration.simulate import DEFAULT_CAMERA, corner_views, planned_scenario, random_scenario
from calibration.solver import FitOptions, fit
from calibration.transforms import invert, transform_error, transform_points

from .conftest import BOARD, TAG

POSE_M, POSE_RAD = 0.5e-3, np.radians(0.05)


def _exact_views(rng, scenario, target):
    return corner_views(rng, scenario, target, DEFAULT_CAMERA, noise_px=0.0)


def test_bound_without_robot_noise_is_the_gauss_newton_covariance():
    rng = np.random.default_rng(1)
    sc = random_scenario(rng, BOARD)
    views = _exact_views(rng, sc, BOARD)
    C = crlb_covariance(views, DEFAULT_CAMERA, sc.T_base_camera, sc.T_flange_target, 0.5)
    J = ReprojectionProblem(views, DEFAULT_CAMERA).jacobian(np.zeros(12), sc.T_base_camera, sc.T_flange_target)
    np.testing.assert_allclose(C, 0.25 * np.linalg.inv(J.T @ J), rtol=1e-5, atol=1e-14)


def test_robot_noise_only_loosens_the_bound_and_vanishes_in_the_limit():
    rng = np.random.default_rng(2)
    sc = random_scenario(rng, TAG)
    views = _exact_views(rng, sc, TAG)
    args = (views, DEFAULT_CAMERA, sc.T_base_camera, sc.T_flange_target, 0.5)
    C0, C1 = crlb_covariance(*args), crlb_covariance(*args, POSE_M, POSE_RAD)
    assert np.linalg.eigvalsh(C1 - C0).min() > -1e-15
    assert np.trace(C1[3:6, 3:6]) > 1.5 * np.trace(C0[3:6, 3:6])
    np.testing.assert_allclose(crlb_covariance(*args, 1e-9, 1e-9), C0, rtol=1e-3, atol=1e-15)


def test_the_pose_noise_fit_is_efficient():
    """Over 20 seeded board trials with robot pose noise, our errors-in-variables fit is at the bound."""
    errs, bound = [], []
    for seed in range(20):
        rng = np.random.default_rng(500 + seed)
        sc = random_scenario(rng, BOARD)
        bound.append(crlb_covariance(_exact_views(np.random.default_rng(0), sc, BOARD), DEFAULT_CAMERA,
                                     sc.T_base_camera, sc.T_flange_target, 0.5, POSE_M, POSE_RAD))
        views = corner_views(rng, sc, BOARD, DEFAULT_CAMERA, 0.5, POSE_M, POSE_RAD)
        result = fit(views, DEFAULT_CAMERA, FitOptions(holdout=False, robot_sigma_m=POSE_M,
                                                       robot_sigma_deg=np.degrees(POSE_RAD)))
        errs.append(transform_error(result.T_base_camera, sc.T_base_camera))
    errs = np.asarray(errs)
    ratio_t = np.sqrt(np.mean(errs[:, 0] ** 2) / np.mean([np.trace(C[3:6, 3:6]) for C in bound]))
    ratio_r = np.sqrt(np.mean(errs[:, 1] ** 2) / np.mean([np.trace(C[0:3, 0:3]) for C in bound]))
    assert 0.6 < ratio_t < 1.4 and 0.6 < ratio_r < 1.4, (ratio_t, ratio_r)
    t, r = camera_error_samples(bound, np.random.default_rng(0), per_trial=100)
    assert t.shape == r.shape == (2000,) and np.all(t >= 0)


@pytest.fixture(scope="module")
def fk():
    from zarm_envs.twin import ForwardKinematics

    return ForwardKinematics()


@pytest.mark.parametrize("target", [TAG, BOARD], ids=["tag", "board"])
def test_view_plan_is_reachable_visible_and_diverse(fk, target):
    rng = np.random.default_rng(7)
    sc = planned_scenario(rng, target, reachable=lambda T: solve_flange_ik(fk, T, tries=4) is not None)
    assert sc.T_base_flange.shape == (15, 4, 4)
    P = target.object_points(np.arange(target.max_corners))
    depths = []
    for T_bf in sc.T_base_flange:
        q = solve_flange_ik(fk, T_bf, tries=4)
        assert q is not None
        np.testing.assert_allclose(fk.T_base_flange(q), T_bf, atol=1e-5)
        assert transform_points(T_bf @ sc.T_flange_target, P)[:, 2].min() >= 0.02  # above the table
        T_ct = invert(sc.T_base_camera) @ T_bf @ sc.T_flange_target
        uv = DEFAULT_CAMERA.project(transform_points(T_ct, P))
        assert np.all((uv > 0) & (uv < [DEFAULT_CAMERA.width - 1, DEFAULT_CAMERA.height - 1]))
        depths.append(T_ct[2, 3])
    max_rot, axis_spread = rotation_diversity(sc.T_base_flange)
    assert max_rot > 60.0 and axis_spread > 0.3
    assert np.ptp(depths) > 0.2


def test_view_plan_tightens_the_bound_over_random_views():
    """Same mounts and seeds: the plan's median Cramer-Rao bound is lower than that of random views."""
    b_plan, b_rand = [], []
    for seed in range(10):
        for gen, out in ((planned_scenario, b_plan), (random_scenario, b_rand)):
            sc = gen(np.random.default_rng(seed), BOARD)
            C = crlb_covariance(_exact_views(np.random.default_rng(0), sc, BOARD), DEFAULT_CAMERA,
                                sc.T_base_camera, sc.T_flange_target, 0.5, POSE_M, POSE_RAD)
            out.append(np.sqrt(np.trace(C[3:6, 3:6])))
    assert np.median(b_plan) < 0.85 * np.median(b_rand), (np.median(b_plan), np.median(b_rand))
