"""Joint fit with robot pose noise (errors in variables): a correction per recorded flange pose.

Every recorded T_base_flange[i] gets a correction (w_i, v_i) (R = exp(w_i) R_i, t = t_i + v_i, base frame)
with a Gaussian prior of `sigma_rad` / `sigma_m` per axis. The normal equations have the bundle-adjustment
structure (12 shared parameters, 6 per view, views independent given the shared ones), so each
Levenberg-Marquardt step eliminates the per-view blocks by a Schur complement: only 12x12 and 6x6 solves.
The Huber loss is applied by iteratively reweighted least squares. The 12x12 marginal covariance of the
shared parameters then includes the robot pose noise.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from calibration.problem import ReprojectionProblem as Problem


def _huber_weights(e: np.ndarray, f_scale: float) -> np.ndarray:
    n = np.linalg.norm(e.reshape(-1, 2), axis=1)
    w = np.where(n <= f_scale, 1.0, f_scale / np.maximum(n, 1e-12))
    return np.repeat(np.sqrt(w), 2)


def refine_with_pose_noise(problem: Problem, T_bc: np.ndarray, T_ft: np.ndarray, prior_weights: np.ndarray,
                           f_scale_px: float, max_iterations: int = 50
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """Refine (T_base_camera, T_flange_target) with per-view flange pose corrections.

    Args:
        problem: the stacked views.
        T_bc: initial T_base_camera.
        T_ft: initial T_flange_target.
        prior_weights: (6,) weights of the correction prior rows (w then v), in pixels per radian / metre.
        f_scale_px: Huber scale [px].
        max_iterations: Levenberg-Marquardt iterations.

    Returns:
        (T_base_camera, T_flange_target, corrections (n, 6), covariance (12, 12) of the shared perturbation
        without the residual variance factor, residual variance s^2 [px^2]).
    """
    n = problem.n_views
    corr = np.zeros((n, 6))
    rows_of = [np.flatnonzero(np.repeat(problem.view_index, 2) == k) for k in range(n)]
    eps = 1e-7

    def reproj(g: np.ndarray, c: np.ndarray) -> np.ndarray:
        return (problem.predict(*problem.transforms(g, T_bc, T_ft), c) - problem.uv).ravel()

    def cost(g: np.ndarray, c: np.ndarray, sw: np.ndarray) -> float:
        r = reproj(g, c) * sw
        return float(r @ r + np.sum((c * prior_weights) ** 2))

    lam = 1e-3
    g0 = np.zeros(12)
    for _ in range(max_iterations):
        r = reproj(g0, corr)
        sw = _huber_weights(r, f_scale_px)
        rw = r * sw
        Jg = np.empty((r.size, 12))
        for j in range(12):
            h = np.zeros(12)
            h[j] = eps
            Jg[:, j] = (reproj(g0 + h, corr) - r) / eps * sw
        Jc = np.empty((r.size, 6))  # column j: d r / d c[k, j] for the rows of view k (views are independent)
        for j in range(6):
            c = corr.copy()
            c[:, j] += eps
            Jc[:, j] = (reproj(g0, c) - r) / eps * sw
        A = Jg.T @ Jg
        bg = Jg.T @ rw
        Bs, Cs, bs = [], [], []
        for k in range(n):
            rk = rows_of[k]
            Bs.append(Jg[rk].T @ Jc[rk])
            Cs.append(Jc[rk].T @ Jc[rk] + np.diag(prior_weights**2))
            bs.append(Jc[rk].T @ rw[rk] + prior_weights**2 * corr[k])
        current = cost(g0, corr, sw)
        improved = False
        for _attempt in range(10):
            S = A + lam * np.diag(np.diag(A))
            rhs = -bg.copy()
            Cinv = []
            for k in range(n):
                Ck = Cs[k] + lam * np.diag(np.diag(Cs[k]))
                Ci = np.linalg.inv(Ck)
                Cinv.append(Ci)
                S -= Bs[k] @ Ci @ Bs[k].T
                rhs += Bs[k] @ Ci @ bs[k]
            dg = np.linalg.solve(S, rhs)
            dc = np.stack([Cinv[k] @ (-bs[k] - Bs[k].T @ dg) for k in range(n)])
            new = cost(dg, corr + dc, sw)
            if new < current:
                T_bc, T_ft = problem.transforms(dg, T_bc, T_ft)
                corr = corr + dc
                lam = max(lam / 3, 1e-9)
                improved = current - new > 1e-14 * max(current, 1e-30)
                break
            lam *= 5
        if not improved:
            break
    # marginal covariance of the shared parameters at the solution (no damping)
    r = reproj(g0, corr)
    sw = _huber_weights(r, f_scale_px)
    Jg = np.empty((r.size, 12))
    for j in range(12):
        h = np.zeros(12)
        h[j] = eps
        Jg[:, j] = (reproj(g0 + h, corr) - r) / eps * sw
    Jc = np.empty((r.size, 6))
    for j in range(6):
        c = corr.copy()
        c[:, j] += eps
        Jc[:, j] = (reproj(g0, c) - r) / eps * sw
    S = Jg.T @ Jg
    for k in range(n):
        rk = rows_of[k]
        Bk = Jg[rk].T @ Jc[rk]
        S -= Bk @ np.linalg.inv(Jc[rk].T @ Jc[rk] + np.diag(prior_weights**2)) @ Bk.T
    rw = r * sw
    m = r.size + 6 * n
    s2 = float(rw @ rw + np.sum((corr * prior_weights) ** 2)) / max(m - 12 - 6 * n, 1)
    return T_bc, T_ft, corr, np.linalg.pinv(S), s2
