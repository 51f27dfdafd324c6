"""The reprojection model of eye-to-hand calibration and its robust least-squares refinement.

Corner j of view i (camera frame OpenCV optical, D the lens distortion):

    u_ij = project(K, D, T_base_camera^-1 @ T_base_flange[i] @ T_flange_target @ P_j)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import cv2
import numpy as np
from scipy.optimize import least_squares

from calibration.camera import CameraIntrinsics, project
from calibration.errors import SolverError
from calibration.transforms import invert, make_T, transform_points
from zarm_envs.rotations import rotvec_to_matrix, rotvecs_to_matrices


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


def solve_pnp(view: View, camera: CameraIntrinsics) -> np.ndarray:
    """T_camera_target of one view by IPPE (planar target), refined by Levenberg-Marquardt."""
    obj = np.ascontiguousarray(view.object_points, np.float64).reshape(-1, 1, 3)
    img = np.ascontiguousarray(view.image_points, np.float64).reshape(-1, 1, 2)
    ok, rvec, tvec = cv2.solvePnP(obj, img, camera.K, camera.D, flags=cv2.SOLVEPNP_IPPE)
    if not ok:
        raise SolverError(f"PnP failed for view {view.name!r}")
    rvec, tvec = cv2.solvePnPRefineLM(obj, img, camera.K, camera.D, rvec, tvec)
    return make_T(cv2.Rodrigues(rvec)[0], tvec)


class ReprojectionProblem:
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


def refine(problem: ReprojectionProblem, T_bc: np.ndarray, T_ft: np.ndarray, loss: str = "huber",
           f_scale_px: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """Robust joint least squares from an initial guess; returns the refined (T_base_camera, T_flange_target)."""
    tol = 1e-15
    for _ in range(2):  # re-linearise once around the first solution
        sol = least_squares(problem.residuals, np.zeros(problem.n_params), args=(T_bc, T_ft), method="trf",
                            loss=loss, f_scale=f_scale_px, x_scale="jac", ftol=tol, xtol=tol,
                            gtol=tol, max_nfev=200)
        if not np.all(np.isfinite(sol.x)):
            raise SolverError("least-squares refinement produced non-finite parameters")
        T_bc, T_ft = problem.transforms(sol.x, T_bc, T_ft)
    return T_bc, T_ft


def per_view_errors(problem: ReprojectionProblem, T_bc: np.ndarray, T_ft: np.ndarray, n_views: int
                     ) -> tuple[np.ndarray, np.ndarray]:
    err = np.linalg.norm(problem.predict(T_bc, T_ft) - problem.uv, axis=1)
    rms = np.array([np.sqrt(np.mean(err[problem.view_index == i] ** 2)) for i in range(n_views)])
    mx = np.array([err[problem.view_index == i].max() for i in range(n_views)])
    return rms, mx


def reprojection_cost(problem: ReprojectionProblem, T_bc: np.ndarray, T_ft: np.ndarray, f_scale: float) -> float:
    r = np.linalg.norm(problem.predict(T_bc, T_ft) - problem.uv, axis=1)
    r = np.where(np.isfinite(r), r, 1e9)
    return float(np.sum(np.where(r < f_scale, 0.5 * r**2, f_scale * (r - 0.5 * f_scale))))


def reprojection(T_base_camera: np.ndarray, T_flange_target: np.ndarray, view: View,
                 camera: CameraIntrinsics) -> np.ndarray:
    """(N, 2) predicted pixels of a view's corners under the fitted transforms."""
    p_cam = transform_points(invert(T_base_camera) @ view.T_base_flange @ T_flange_target, view.object_points)
    return project(p_cam, camera.K, camera.D)
