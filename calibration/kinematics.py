"""Joint angles that reach a flange pose on the twin (numerical IK): where a planned calibration view is
reachable, and how the synthetic datasets pose the arm. Forward kinematics is `zarm_envs.twin`'s."""

from __future__ import annotations

import numpy as np

from zarm_envs.rotations import matrix_to_rotvec
from zarm_envs.twin import HOME, ForwardKinematics

ROTATION_WEIGHT_M = 0.2
"""Weight of the rotation residual [m/rad]: 1 rad of orientation error counts as 0.2 m of position error."""


def solve_flange_ik(fk: ForwardKinematics, T_base_flange: np.ndarray, rng: np.random.Generator | None = None,
                    tries: int = 8, tol: float = 1e-6) -> np.ndarray | None:
    """Joint angles [rad] within the joint ranges that put the flange at `T_base_flange`, or None.

    Bounded least squares with the analytic Jacobian, from the twin's `HOME` posture, then from random
    perturbations of it (up to 1.5 rad per joint).

    Args:
        fk: the arm's forward kinematics.
        T_base_flange: the 4x4 flange pose to reach [m].
        rng: draws the restarts; default: seeded with 0 (deterministic).
        tries: how many starts.
        tol: largest accepted residual: position [m], rotation [rad] times `ROTATION_WEIGHT_M`.
    """
    from scipy.optimize import least_squares

    rng = np.random.default_rng(0) if rng is None else rng
    lo, hi = fk.joint_ranges[:, 0], fk.joint_ranges[:, 1]
    R_target = T_base_flange[:3, :3]

    def residual(q: np.ndarray) -> np.ndarray:
        T = fk.T_base_flange(q)
        return np.concatenate([T[:3, 3] - T_base_flange[:3, 3],
                               ROTATION_WEIGHT_M * matrix_to_rotvec(R_target.T @ T[:3, :3])])

    def jacobian(q: np.ndarray) -> np.ndarray:  # rotation rows: small-error form of the rotation residual
        J = fk.flange_jacobian(q)
        return np.vstack([J[:3], ROTATION_WEIGHT_M * R_target.T @ J[3:]])

    for k in range(tries):
        q0 = np.clip(HOME + (rng.uniform(-1.5, 1.5, len(HOME)) if k else 0.0), lo + 1e-3, hi - 1e-3)
        solution = least_squares(residual, q0, jac=jacobian, bounds=(lo, hi), xtol=1e-12, ftol=1e-12, gtol=1e-12,
                                 max_nfev=300)
        if np.max(np.abs(residual(solution.x))) < tol:
            return solution.x
    return None
