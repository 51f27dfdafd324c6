"""Cramer-Rao lower bound of the eye-to-hand calibration: the best accuracy any unbiased estimator can reach.

Model (the one `calibration.simulate.corner_views` draws from and `calibration.pose_noise` fits): corner j of
view i is observed with Gaussian noise `sigma_px` per pixel coordinate at

    u_ij = project(K, D, T_base_camera^-1 @ T_base_flange[i] @ T_flange_target @ P_j),

and the *recorded* flange pose of view i is the true one with Gaussian noise `sigma_m` per axis on the
translation and `sigma_rad` per axis of a base-frame rotation (R_rec = exp(n) R_true). Unknowns: the 12 shared
parameters (T_base_camera and T_flange_target as left perturbations, the parameterisation of
`calibration.problem.ReprojectionProblem`) and the 6 true-pose parameters of every view (nuisance). The Fisher
information of the shared parameters is the Schur complement of the per-view blocks; its inverse is the bound.
Evaluated at the true values (noise-free corners), so it is a property of the view geometry alone.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from calibration.camera import CameraIntrinsics
from calibration.problem import ReprojectionProblem, View


def crlb_covariance(views: Sequence[View], camera: CameraIntrinsics, T_base_camera: np.ndarray,
                    T_flange_target: np.ndarray, sigma_px: float, sigma_m: float = 0.0,
                    sigma_rad: float = 0.0) -> np.ndarray:
    """12x12 Cramer-Rao bound on the covariance of (w_bc, v_bc, w_ft, v_ft) [rad, m].

    Args:
        views: the views with their *true* flange poses and the corners' object points (image points unused).
        camera: intrinsics.
        T_base_camera: true camera pose.
        T_flange_target: true target mount.
        sigma_px: corner noise per pixel coordinate [px].
        sigma_m: robot pose noise per translation axis [m] (0: poses exact).
        sigma_rad: robot pose noise per rotation axis [rad] (0: poses exact).

    Returns:
        The bound; `sqrt(trace(C[3:6, 3:6]))` is the least RMS camera position error [m],
        `sqrt(trace(C[0:3, 0:3]))` the least RMS camera rotation error [rad].
    """
    problem = ReprojectionProblem(views, camera)
    n = problem.n_views
    eps = 1e-6
    zero = np.zeros((n, 6))

    def pred(g: np.ndarray, c: np.ndarray) -> np.ndarray:
        return problem.predict(*problem.transforms(g, T_base_camera, T_flange_target), c).ravel()

    Jg = np.empty((2 * len(problem.uv), 12))
    for k in range(12):
        h = np.zeros(12)
        h[k] = eps
        Jg[:, k] = (pred(h, zero) - pred(-h, zero)) / (2 * eps)
    Jc = np.empty((2 * len(problem.uv), 6))  # views are independent: perturb every view's parameter k at once
    for k in range(6):
        c = zero.copy()
        c[:, k] = eps
        Jc[:, k] = (pred(np.zeros(12), c) - pred(np.zeros(12), -c)) / (2 * eps)
    Jg /= sigma_px
    Jc /= sigma_px
    F = Jg.T @ Jg
    if sigma_m > 0 or sigma_rad > 0:
        prior = np.array([1 / max(sigma_rad, 1e-12) ** 2] * 3 + [1 / max(sigma_m, 1e-12) ** 2] * 3)
        rows = np.repeat(problem.view_index, 2)
        for i in range(n):
            r = rows == i
            B = Jg[r].T @ Jc[r]
            F -= B @ np.linalg.solve(Jc[r].T @ Jc[r] + np.diag(prior), B.T)
    return np.linalg.inv(F)


def camera_error_samples(covariances: Sequence[np.ndarray], rng: np.random.Generator, per_trial: int = 400
                         ) -> tuple[np.ndarray, np.ndarray]:
    """Camera position [mm] and rotation [deg] errors an efficient estimator would make in each trial.

    Draws `per_trial` Gaussian errors from every trial's bound (pooled), so medians and percentiles compare
    directly with a benchmark's error distribution over the same trials.
    """
    t, r = [], []
    for C in covariances:
        e = rng.multivariate_normal(np.zeros(6), C[:6, :6], per_trial)
        r.append(np.degrees(np.linalg.norm(e[:, :3], axis=1)))
        t.append(np.linalg.norm(e[:, 3:6], axis=1) * 1e3)
    return np.concatenate(t), np.concatenate(r)
