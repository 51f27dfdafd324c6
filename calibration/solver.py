"""Joint eye-to-hand fit of T_base_camera and T_flange_target on corner reprojection error.

Pipeline: per-view PnP (IPPE) -> OpenCV closed forms (PARK, HORAUD, SHAH) as initial guesses -> joint
robust least squares over both transforms on every corner of every view (scipy `least_squares`, Huber loss)
-> views whose reprojection RMS is far above the others are rejected and the fit redone -> covariance of
the parameters from the Jacobian (expected 1-sigma error, pixel noise only) -> leave-one-out hold-out error.

Model of corner j of view i (camera frame OpenCV optical, D the lens distortion):

    u_ij = project(K, D, T_base_camera^-1 @ T_base_flange[i] @ T_flange_target @ P_j)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import cv2
import numpy as np
from scipy.optimize import least_squares

from calibration.camera import CameraIntrinsics, project
from calibration.closed_form import closed_form
from calibration.errors import DegenerateDataError, SolverError
from calibration.transforms import (
    check_transform,
    invert,
    make_T,
    rotation_angle,
    rotation_distance,
    rotvec_to_matrix,
    rotvecs_to_matrices,
    transform_points,
)


class View(NamedTuple):
    """One usable view: a flange pose and the matched corners.

    Attributes:
        name: label (the image path in a dataset).
        T_base_flange: 4x4 flange pose in the base frame [m].
        image_points: (N, 2) detected corners [px], OpenCV pixel convention, distorted image.
        object_points: (N, 3) the same corners in the target frame [m].
    """

    name: str
    T_base_flange: np.ndarray
    image_points: np.ndarray
    object_points: np.ndarray


@dataclass(frozen=True)
class FitOptions:
    """Solver settings.

    Attributes:
        min_views: fewest usable views; fewer is refused with `DegenerateDataError`.
        initial_methods: closed forms tried as initial guesses (the best by reprojection error is refined).
        spread_methods: closed forms whose spread is reported (includes the initial ones).
        loss: scipy robust loss.
        f_scale_px: residual scale of the robust loss [px].
        outlier_factor: a view is an outlier when its RMS exceeds this times the median view RMS ...
        outlier_min_px: ... and this absolute floor [px].
        max_outlier_rounds: reject-and-refit rounds.
        holdout: compute the leave-one-out hold-out error (one refit per view).
        min_rotation_deg: warn when the largest rotation between any two flange poses is below this [deg].
        robot_sigma_m: robot pose noise per axis [m]; with `robot_sigma_deg`, when either is > 0, every
            recorded flange pose gets a correction with this Gaussian prior (errors in variables), and the
            expected error includes robot pose noise. 0: poses are taken as exact.
        robot_sigma_deg: robot rotation noise per axis [deg].
    """

    min_views: int = 6
    initial_methods: tuple[str, ...] = ("PARK", "HORAUD", "SHAH")
    spread_methods: tuple[str, ...] = ("PARK", "HORAUD", "SHAH")
    loss: str = "huber"
    f_scale_px: float = 2.0
    outlier_factor: float = 4.0
    outlier_min_px: float = 1.5
    max_outlier_rounds: int = 3
    holdout: bool = True
    min_rotation_deg: float = 30.0
    robot_sigma_m: float = 0.0
    robot_sigma_deg: float = 0.0


class ViewReport(NamedTuple):
    """Per-view outcome: whether it was used, why not, and its residuals [px]."""

    name: str
    used: bool
    reason: str
    corners: int
    rms_px: float
    max_px: float
    holdout_rms_px: float


@dataclass
class FitResult:
    """Outcome of `fit`.

    Attributes:
        T_base_camera: camera (OpenCV optical) pose in the base frame.
        T_flange_target: target pose in the flange frame.
        sigma_camera_mm: expected 1-sigma error (RMS of the 3-D error) of the camera position [mm].
        sigma_camera_deg: expected 1-sigma rotation error of the camera [deg].
        sigma_target_mm: same for the target position on the flange [mm].
        sigma_target_deg: same for the target rotation [deg].
        rms_px: reprojection RMS over the corners of the used views [px].
        max_px: largest corner reprojection error of the used views [px].
        holdout_rms_px: leave-one-out RMS: each used view predicted by a fit without it [px] (nan if off).
        views: per-view reports, in input order.
        closed_form: each closed form's T_base_camera.
        closed_form_spread_mm: largest distance between the closed forms' camera positions [mm].
        closed_form_spread_deg: largest angle between the closed forms' camera rotations [deg].
        initial_method: the closed form the refinement started from.
        covariance: 12x12 parameter covariance (camera rotation, camera translation, target rotation,
            target translation; rotations as left perturbations in the base / flange frame) [rad, m]; includes
            robot pose noise only when the options give it.
        warnings: problems a user must know about.
        robot_noise: the robot pose noise the fit modelled, per axis (m, deg); (0, 0): poses taken as exact.
    """

    T_base_camera: np.ndarray
    T_flange_target: np.ndarray
    sigma_camera_mm: float
    sigma_camera_deg: float
    sigma_target_mm: float
    sigma_target_deg: float
    rms_px: float
    max_px: float
    holdout_rms_px: float
    views: list[ViewReport]
    closed_form: dict[str, np.ndarray]
    closed_form_spread_mm: float
    closed_form_spread_deg: float
    initial_method: str
    covariance: np.ndarray
    warnings: list[str] = field(default_factory=list)
    robot_noise: tuple[float, float] = (0.0, 0.0)

    @property
    def views_used(self) -> int:
        """Number of views in the final fit."""
        return sum(v.used for v in self.views)


def solve_pnp(view: View, camera: CameraIntrinsics) -> np.ndarray:
    """T_camera_target of one view by IPPE (planar target), refined by Levenberg-Marquardt."""
    obj = np.ascontiguousarray(view.object_points, np.float64).reshape(-1, 1, 3)
    img = np.ascontiguousarray(view.image_points, np.float64).reshape(-1, 1, 2)
    ok, rvec, tvec = cv2.solvePnP(obj, img, camera.K, camera.D, flags=cv2.SOLVEPNP_IPPE)
    if not ok:
        raise SolverError(f"PnP failed for view {view.name!r}")
    rvec, tvec = cv2.solvePnPRefineLM(obj, img, camera.K, camera.D, rvec, tvec)
    return make_T(cv2.Rodrigues(rvec)[0], tvec)


class _Problem:
    """Stacked corners of several views and the residual function.

    Parameters: x = (w_bc, v_bc, w_ft, v_ft) perturbations of the two transforms (R = exp(w) R0, t = t0 + v).
    `predict` optionally applies per-view flange pose corrections (see `calibration.pose_noise`).
    """

    def __init__(self, views: Sequence[View], camera: CameraIntrinsics) -> None:
        counts = [len(v.image_points) for v in views]
        self.n_views = len(views)
        self.view_index = np.repeat(np.arange(len(views)), counts)
        self.P_target = np.concatenate([np.asarray(v.object_points, float) for v in views])
        self.uv = np.concatenate([np.asarray(v.image_points, float) for v in views])
        self.R_bf_views = np.stack([v.T_base_flange[:3, :3] for v in views])
        self.t_bf_views = np.stack([v.T_base_flange[:3, 3] for v in views])
        self.R_bf = self.R_bf_views[self.view_index]
        self.t_bf = self.t_bf_views[self.view_index]
        self.K, self.D = camera.K, camera.D
        self.n_params = 12

    @staticmethod
    def transforms(x: np.ndarray, T0_bc: np.ndarray, T0_ft: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Apply the perturbation x[:12] = (w_bc, v_bc, w_ft, v_ft): R = exp(w) R0, t = t0 + v."""
        T_bc = make_T(rotvec_to_matrix(x[0:3]) @ T0_bc[:3, :3], T0_bc[:3, 3] + x[3:6])
        T_ft = make_T(rotvec_to_matrix(x[6:9]) @ T0_ft[:3, :3], T0_ft[:3, 3] + x[9:12])
        return T_bc, T_ft

    def predict(self, T_bc: np.ndarray, T_ft: np.ndarray, corrections: np.ndarray | None = None) -> np.ndarray:
        """(N, 2) predicted pixels of every corner (flange poses corrected by `corrections` (n, 6) if given)."""
        R_bf, t_bf = self.R_bf, self.t_bf
        if corrections is not None:
            R_views = rotvecs_to_matrices(corrections[:, :3]) @ self.R_bf_views
            R_bf = R_views[self.view_index]
            t_bf = (self.t_bf_views + corrections[:, 3:])[self.view_index]
        q = self.P_target @ T_ft[:3, :3].T + T_ft[:3, 3]
        q = np.einsum("nij,nj->ni", R_bf, q) + t_bf
        p_cam = (q - T_bc[:3, 3]) @ T_bc[:3, :3]
        return project(p_cam, self.K, self.D)

    def residuals(self, x: np.ndarray, T0_bc: np.ndarray, T0_ft: np.ndarray) -> np.ndarray:
        return (self.predict(*self.transforms(x, T0_bc, T0_ft)) - self.uv).ravel()

    def jacobian(self, x: np.ndarray, T0_bc: np.ndarray, T0_ft: np.ndarray) -> np.ndarray:
        """Central-difference Jacobian of the raw (non-robust) residuals."""
        J = np.empty((self.residuals(x, T0_bc, T0_ft).size, self.n_params))
        for k in range(self.n_params):
            h = np.zeros(self.n_params)
            h[k] = 1e-6
            J[:, k] = (self.residuals(x + h, T0_bc, T0_ft) - self.residuals(x - h, T0_bc, T0_ft)) / 2e-6
        return J


def _refine(problem: _Problem, T_bc: np.ndarray, T_ft: np.ndarray, options: FitOptions
            ) -> tuple[np.ndarray, np.ndarray]:
    """Robust joint least squares from an initial guess; returns the refined (T_base_camera, T_flange_target)."""
    tol = 1e-15
    for _ in range(2):  # re-linearise once around the first solution
        sol = least_squares(problem.residuals, np.zeros(problem.n_params), args=(T_bc, T_ft), method="trf",
                            loss=options.loss, f_scale=options.f_scale_px, x_scale="jac", ftol=tol, xtol=tol,
                            gtol=tol, max_nfev=200)
        if not np.all(np.isfinite(sol.x)):
            raise SolverError("least-squares refinement produced non-finite parameters")
        T_bc, T_ft = problem.transforms(sol.x, T_bc, T_ft)
    return T_bc, T_ft


def _per_view_errors(problem: _Problem, T_bc: np.ndarray, T_ft: np.ndarray, n_views: int
                     ) -> tuple[np.ndarray, np.ndarray]:
    err = np.linalg.norm(problem.predict(T_bc, T_ft) - problem.uv, axis=1)
    rms = np.array([np.sqrt(np.mean(err[problem.view_index == i] ** 2)) for i in range(n_views)])
    mx = np.array([err[problem.view_index == i].max() for i in range(n_views)])
    return rms, mx


def _reprojection_cost(problem: _Problem, T_bc: np.ndarray, T_ft: np.ndarray, f_scale: float) -> float:
    r = np.linalg.norm(problem.predict(T_bc, T_ft) - problem.uv, axis=1)
    r = np.where(np.isfinite(r), r, 1e9)
    return float(np.sum(np.where(r < f_scale, 0.5 * r**2, f_scale * (r - 0.5 * f_scale))))


def rotation_diversity(T_base_flange: Sequence[np.ndarray]) -> tuple[float, float]:
    """Largest rotation between two flange poses [deg], and how non-parallel the relative rotation axes are.

    Returns:
        (max_pairwise_deg, axis_spread): axis_spread is the ratio of the second to the first singular value
        of the stacked unit axes of all relative rotations above 5 deg (0: all about one axis).
    """
    Rs = [T[:3, :3] for T in T_base_flange]
    best, axes = 0.0, []
    for i in range(len(Rs)):
        for j in range(i + 1, len(Rs)):
            R_rel = Rs[i].T @ Rs[j]
            ang = rotation_angle(R_rel)
            best = max(best, ang)
            if ang > np.radians(5.0):
                w = cv2.Rodrigues(R_rel)[0].ravel()
                axes.append(w / np.linalg.norm(w))
    if len(axes) < 2:
        return float(np.degrees(best)), 0.0
    s = np.linalg.svd(np.asarray(axes), compute_uv=False)
    return float(np.degrees(best)), float(s[1] / s[0])


def fit(views: Sequence[View], camera: CameraIntrinsics, options: FitOptions | None = None,
        dropped: Sequence[tuple[str, str]] = ()) -> FitResult:
    """Fit T_base_camera and T_flange_target to the views.

    Args:
        views: usable views (flange pose and matched corners each).
        camera: intrinsics of the images.
        options: solver settings.
        dropped: (name, reason) of views already dropped before the fit (e.g. by detection), reported as unused.

    Raises:
        DegenerateDataError: fewer than `options.min_views` usable views.
        SolverError: the fit did not produce a finite solution.
    """
    options = options or FitOptions()
    views = list(views)
    for v in views:
        check_transform(v.T_base_flange, f"T_base_flange of view {v.name!r}")
    if len(views) < options.min_views:
        raise DegenerateDataError(
            f"only {len(views)} usable views (need at least {options.min_views}); the transforms are not "
            "determined. Record more robot poses with different orientations"
            + ("; dropped: " + "; ".join(f"{n}: {r}" for n, r in dropped) if dropped else ""))
    warnings: list[str] = []
    max_rot, axis_spread = rotation_diversity([v.T_base_flange for v in views])
    if max_rot < options.min_rotation_deg:
        warnings.append(f"low rotation diversity: the largest rotation between two flange poses is {max_rot:.1f} deg "
                        f"(< {options.min_rotation_deg:.0f} deg); the camera translation is poorly determined")
    elif axis_spread < 0.1:
        warnings.append(f"rotation axes nearly parallel (spread {axis_spread:.3f}): rotate the flange about at least "
                        "two different axes")

    T_ct = [solve_pnp(v, camera) for v in views]
    T_bf = [v.T_base_flange for v in views]
    problem = _Problem(views, camera)
    candidates: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for method in dict.fromkeys((*options.initial_methods, *options.spread_methods)):
        try:
            T_bc0, T_ft0 = closed_form(method, T_bf, T_ct)
        except (cv2.error, SolverError, np.linalg.LinAlgError) as exc:
            warnings.append(f"closed form {method} failed: {getattr(exc, 'err', None) or exc}")
            continue
        if np.all(np.isfinite(T_bc0)) and np.all(np.isfinite(T_ft0)):
            candidates[method] = (T_bc0, T_ft0)
    if not candidates:  # degenerate motion: start from the first view with the target on the flange origin
        candidates["FIRST_VIEW"] = (T_bf[0] @ invert(T_ct[0]), np.eye(4))
    spread_mm, spread_deg = _spread([candidates[m][0] for m in options.spread_methods if m in candidates])
    starts = [m for m in options.initial_methods if m in candidates] or list(candidates)
    initial = min(starts, key=lambda m: _reprojection_cost(problem, *candidates[m], options.f_scale_px))
    T_bc, T_ft = _refine(problem, *candidates[initial], options)

    used = np.ones(len(views), bool)
    reasons = [""] * len(views)
    for _ in range(options.max_outlier_rounds):
        rms, _mx = _per_view_errors(problem, T_bc, T_ft, len(views))
        threshold = max(options.outlier_factor * float(np.median(rms[used])), options.outlier_min_px)
        bad = [i for i in np.argsort(-rms) if used[i] and rms[i] > threshold]
        bad = bad[: max(0, int(used.sum()) - options.min_views)]
        if not bad:
            break
        for i in bad:
            used[i] = False
            reasons[i] = f"outlier: reprojection RMS {rms[i]:.2f} px > {threshold:.2f} px"
        sub = _Problem([v for v, u in zip(views, used) if u], camera)
        T_bc, T_ft = _refine(sub, T_bc, T_ft, options)
    if (~used).any():
        warnings.append(f"{int((~used).sum())} outlier view(s) rejected: "
                        + ", ".join(views[i].name for i in np.flatnonzero(~used)))

    kept = [v for v, u in zip(views, used) if u]
    pose_prior = None
    if options.robot_sigma_m > 0 or options.robot_sigma_deg > 0:
        # errors in variables; prior rows in pixel-equivalent units s_px / sigma, s_px from the exact-pose fit
        from calibration.pose_noise import refine_with_pose_noise

        plain = _Problem(kept, camera)
        s_px = max(float(np.sqrt(np.mean((plain.predict(T_bc, T_ft) - plain.uv) ** 2))), 0.05)
        w_rot = s_px / max(np.radians(options.robot_sigma_deg), 1e-6)
        w_pos = s_px / max(options.robot_sigma_m, 1e-7)
        pose_prior = np.array([w_rot] * 3 + [w_pos] * 3)

        def refine_eiv(vs: list[View], T_bc0: np.ndarray, T_ft0: np.ndarray):
            return refine_with_pose_noise(_Problem(vs, camera), T_bc0, T_ft0, pose_prior, options.f_scale_px)

        T_bc, T_ft, _corrections, cov_unit, s2 = refine_eiv(kept, T_bc, T_ft)
        cov = s2 * cov_unit
    final = _Problem(kept, camera)
    if pose_prior is None:
        r = final.residuals(np.zeros(12), T_bc, T_ft)
        J = final.jacobian(np.zeros(12), T_bc, T_ft)
        s2 = float(r @ r) / max(r.size - 12, 1)
        cov = s2 * np.linalg.pinv(J.T @ J)
    sig = [float(np.sqrt(max(np.trace(cov[k:k + 3, k:k + 3]), 0.0))) for k in (0, 3, 6, 9)]

    rms, mx = _per_view_errors(problem, T_bc, T_ft, len(views))
    holdout = np.full(len(views), np.nan)
    if options.holdout and len(kept) > options.min_views:
        loo = FitOptions(**{**options.__dict__, "holdout": False})
        for i in np.flatnonzero(used):
            others = [v for k, (v, u) in enumerate(zip(views, used)) if u and k != i]
            if pose_prior is None:
                T_bc_i, T_ft_i = _refine(_Problem(others, camera), T_bc, T_ft, loo)
            else:
                T_bc_i, T_ft_i = refine_eiv(others, T_bc, T_ft)[:2]
            holdout[i] = _per_view_errors(_Problem([views[i]], camera), T_bc_i, T_ft_i, 1)[0][0]
    err_used = np.linalg.norm(final.predict(T_bc, T_ft) - final.uv, axis=1)  # at the recorded poses
    sigma_mm, sigma_deg = sig[1] * 1e3, float(np.degrees(sig[0]))
    if sigma_mm > 5.0 or sigma_deg > 0.5:
        warnings.append(f"large expected error ({sigma_mm:.1f} mm, {sigma_deg:.2f} deg 1-sigma): add views with more "
                        "rotation and target positions spread over the image")
    reports = [ViewReport(v.name, bool(used[i]), reasons[i], len(v.image_points), float(rms[i]), float(mx[i]),
                          float(holdout[i])) for i, v in enumerate(views)]
    reports += [ViewReport(name, False, reason, 0, float("nan"), float("nan"), float("nan")) for name, reason in dropped]
    used_holdout = holdout[used]
    return FitResult(
        T_base_camera=T_bc, T_flange_target=T_ft,
        sigma_camera_mm=sigma_mm, sigma_camera_deg=sigma_deg,
        sigma_target_mm=sig[3] * 1e3, sigma_target_deg=float(np.degrees(sig[2])),
        rms_px=float(np.sqrt(np.mean(err_used**2))), max_px=float(err_used.max()),
        holdout_rms_px=float(np.sqrt(np.mean(used_holdout**2))) if np.all(np.isfinite(used_holdout)) else float("nan"),
        views=reports, closed_form={m: c[0] for m, c in candidates.items()},
        closed_form_spread_mm=spread_mm, closed_form_spread_deg=spread_deg, initial_method=initial,
        covariance=cov, warnings=warnings, robot_noise=(options.robot_sigma_m, options.robot_sigma_deg))


def _spread(Ts: list[np.ndarray]) -> tuple[float, float]:
    mm = deg = 0.0
    for i in range(len(Ts)):
        for j in range(i + 1, len(Ts)):
            mm = max(mm, float(np.linalg.norm(Ts[i][:3, 3] - Ts[j][:3, 3])) * 1e3)
            deg = max(deg, float(np.degrees(rotation_distance(Ts[i][:3, :3], Ts[j][:3, :3]))))
    return mm, deg


def reprojection(T_base_camera: np.ndarray, T_flange_target: np.ndarray, view: View,
                 camera: CameraIntrinsics) -> np.ndarray:
    """(N, 2) predicted pixels of a view's corners under the fitted transforms."""
    p_cam = transform_points(invert(T_base_camera) @ view.T_base_flange @ T_flange_target, view.object_points)
    return project(p_cam, camera.K, camera.D)
