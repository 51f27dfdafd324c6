"""Joint eye-to-hand fit of T_base_camera and T_flange_target on corner reprojection error.

Pipeline: per-view PnP (IPPE) -> OpenCV closed forms (PARK, HORAUD, SHAH) as initial guesses -> joint
robust least squares over both transforms on every corner of every view (scipy `least_squares`, Huber loss)
-> views whose reprojection RMS is far above the others are rejected and the fit redone -> covariance of
the parameters from the Jacobian (expected 1-sigma error) -> leave-one-out hold-out error. The model and the
refinement are in `calibration.problem`, the optional robot pose noise model in `calibration.pose_noise`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import cv2
import numpy as np

from calibration.camera import CameraIntrinsics
from calibration.closed_form import closed_form
from calibration.diagnostics import closed_form_spread, rotation_diversity
from calibration.errors import DegenerateDataError, SolverError
from calibration.problem import (
    ReprojectionProblem,
    View,
    per_view_errors,
    refine,
    reprojection,
    reprojection_cost,
    solve_pnp,
)
from calibration.transforms import check_transform, invert

__all__ = ["FitOptions", "FitResult", "View", "ViewReport", "fit", "reprojection", "solve_pnp"]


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
    problem = ReprojectionProblem(views, camera)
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
    spread_mm, spread_deg = closed_form_spread([candidates[m][0] for m in options.spread_methods if m in candidates])
    starts = [m for m in options.initial_methods if m in candidates] or list(candidates)
    initial = min(starts, key=lambda m: reprojection_cost(problem, *candidates[m], options.f_scale_px))
    T_bc, T_ft = refine(problem, *candidates[initial], options.loss, options.f_scale_px)

    used = np.ones(len(views), bool)
    reasons = [""] * len(views)
    for _ in range(options.max_outlier_rounds):
        rms, _mx = per_view_errors(problem, T_bc, T_ft, len(views))
        threshold = max(options.outlier_factor * float(np.median(rms[used])), options.outlier_min_px)
        bad = [i for i in np.argsort(-rms) if used[i] and rms[i] > threshold]
        bad = bad[: max(0, int(used.sum()) - options.min_views)]
        if not bad:
            break
        for i in bad:
            used[i] = False
            reasons[i] = f"outlier: reprojection RMS {rms[i]:.2f} px > {threshold:.2f} px"
        sub = ReprojectionProblem([v for v, u in zip(views, used) if u], camera)
        T_bc, T_ft = refine(sub, T_bc, T_ft, options.loss, options.f_scale_px)
    if (~used).any():
        warnings.append(f"{int((~used).sum())} outlier view(s) rejected: "
                        + ", ".join(views[i].name for i in np.flatnonzero(~used)))

    kept = [v for v, u in zip(views, used) if u]
    pose_prior = None
    if options.robot_sigma_m > 0 or options.robot_sigma_deg > 0:
        # errors in variables; prior rows in pixel-equivalent units s_px / sigma, s_px from the exact-pose fit
        from calibration.pose_noise import refine_with_pose_noise

        plain = ReprojectionProblem(kept, camera)
        s_px = max(float(np.sqrt(np.mean((plain.predict(T_bc, T_ft) - plain.uv) ** 2))), 0.05)
        w_rot = s_px / max(np.radians(options.robot_sigma_deg), 1e-6)
        w_pos = s_px / max(options.robot_sigma_m, 1e-7)
        pose_prior = np.array([w_rot] * 3 + [w_pos] * 3)

        def refine_eiv(vs: list[View], T_bc0: np.ndarray, T_ft0: np.ndarray):
            return refine_with_pose_noise(ReprojectionProblem(vs, camera), T_bc0, T_ft0, pose_prior, options.f_scale_px)

        T_bc, T_ft, _corrections, cov_unit, s2 = refine_eiv(kept, T_bc, T_ft)
        cov = s2 * cov_unit
    final = ReprojectionProblem(kept, camera)
    if pose_prior is None:
        r = final.residuals(np.zeros(12), T_bc, T_ft)
        J = final.jacobian(np.zeros(12), T_bc, T_ft)
        s2 = float(r @ r) / max(r.size - 12, 1)
        cov = s2 * np.linalg.pinv(J.T @ J)
    sig = [float(np.sqrt(max(np.trace(cov[k:k + 3, k:k + 3]), 0.0))) for k in (0, 3, 6, 9)]

    rms, mx = per_view_errors(problem, T_bc, T_ft, len(views))
    holdout = np.full(len(views), np.nan)
    if options.holdout and len(kept) > options.min_views:
        for i in np.flatnonzero(used):
            others = [v for k, (v, u) in enumerate(zip(views, used)) if u and k != i]
            if pose_prior is None:
                T_bc_i, T_ft_i = refine(ReprojectionProblem(others, camera), T_bc, T_ft, options.loss,
                                        options.f_scale_px)
            else:
                T_bc_i, T_ft_i = refine_eiv(others, T_bc, T_ft)[:2]
            holdout[i] = per_view_errors(ReprojectionProblem([views[i]], camera), T_bc_i, T_ft_i, 1)[0][0]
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
