"""Flange poses from joint angles through the twin's own MJCF (consistent with the simulator by construction)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from calibration.transforms import invert, make_T

ZARM_MODEL = "zarm_s622/zarm_s622.xml"
"""The Z-Arm S622 robot-only MJCF, relative to zarm_envs' assets folder."""

JOINT_NAMES: tuple[str, ...] = tuple(f"joint{i}" for i in range(1, 7))
FLANGE_SITE = "attachment_site"
BASE_BODY = "base"
HOME_Q = np.array([0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0])
"""The posture inverse kinematics starts from [rad]."""


class ForwardKinematics:
    """T_base_flange of the Z-Arm S622 twin (or any arm MJCF with the same names) from joint angles.

    The base frame is the frame of the model's `base` body (the world frame if it has none); the flange
    frame is the `attachment_site` (z out of the flange).

    Args:
        model_path: MJCF file; default: the Z-Arm S622 shipped with zarm_envs.
        joint_names: the six joints, in the order of the CSV columns j1..j6.
    """

    def __init__(self, model_path: str | Path | None = None, joint_names: tuple[str, ...] = JOINT_NAMES) -> None:
        import mujoco

        if model_path is None:
            from zarm_envs._paths import asset_path

            model_path = asset_path(ZARM_MODEL)
        self.model_path = Path(model_path)
        self.model = mujoco.MjModel.from_xml_path(str(self.model_path))
        self.data = mujoco.MjData(self.model)
        self._mujoco = mujoco
        self.qpos_adr = []
        for name in joint_names:
            jid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid < 0:
                raise ValueError(f"joint {name!r} not found in {self.model_path}")
            self.qpos_adr.append(int(self.model.jnt_qposadr[jid]))
        self.site_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, FLANGE_SITE)
        if self.site_id < 0:
            raise ValueError(f"site {FLANGE_SITE!r} not found in {self.model_path}")
        self.base_id = max(mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY), 0)

    def T_base_flange(self, q: np.ndarray) -> np.ndarray:
        """Flange pose in the base frame for joint angles q (6,) [rad]."""
        q = np.asarray(q, float).reshape(-1)
        if q.shape != (len(self.qpos_adr),) or not np.all(np.isfinite(q)):
            raise ValueError(f"expected {len(self.qpos_adr)} finite joint angles [rad], got {q.tolist()}")
        self.data.qpos[:] = self.model.qpos0
        self.data.qpos[self.qpos_adr] = q
        self._mujoco.mj_kinematics(self.model, self.data)
        T_world_flange = make_T(self.data.site_xmat[self.site_id].reshape(3, 3), self.data.site_xpos[self.site_id])
        T_world_base = make_T(self.data.xmat[self.base_id].reshape(3, 3), self.data.xpos[self.base_id])
        return invert(T_world_base) @ T_world_flange

    def solve_ik(self, T_base_flange: np.ndarray, rng: np.random.Generator | None = None, tries: int = 8,
                 tol: float = 1e-6) -> np.ndarray | None:
        """Joint angles [rad] within the joint ranges that put the flange at `T_base_flange` (within `tol` m and
        `tol`/0.2 rad), or None. Starts from the twin's home posture, then from random perturbations of it."""
        from scipy.optimize import least_squares

        from calibration.transforms import matrix_to_rotvec

        rng = np.random.default_rng(0) if rng is None else rng
        jids = [int(np.flatnonzero(self.model.jnt_qposadr == a)[0]) for a in self.qpos_adr]
        lo, hi = self.model.jnt_range[jids, 0], self.model.jnt_range[jids, 1]

        def residual(q: np.ndarray) -> np.ndarray:
            T = self.T_base_flange(q)
            return np.concatenate([T[:3, 3] - T_base_flange[:3, 3],
                                   0.2 * matrix_to_rotvec(T_base_flange[:3, :3].T @ T[:3, :3])])

        jp, jr = np.zeros((3, self.model.nv)), np.zeros((3, self.model.nv))
        dofs = [int(self.model.jnt_dofadr[j]) for j in jids]

        def jacobian(q: np.ndarray) -> np.ndarray:  # analytic site Jacobian (rotation part: small-error form)
            self.T_base_flange(q)
            self._mujoco.mj_comPos(self.model, self.data)
            self._mujoco.mj_jacSite(self.model, self.data, jp, jr, self.site_id)
            R_wb = self.data.xmat[self.base_id].reshape(3, 3)
            return np.vstack([R_wb.T @ jp[:, dofs], 0.2 * T_base_flange[:3, :3].T @ R_wb.T @ jr[:, dofs]])

        for k in range(tries):
            q0 = np.clip(HOME_Q + (rng.uniform(-1.5, 1.5, 6) if k else 0.0), lo + 1e-3, hi - 1e-3)
            sol = least_squares(residual, q0, jac=jacobian, bounds=(lo, hi), xtol=1e-12, ftol=1e-12, gtol=1e-12,
                                max_nfev=300)
            if np.max(np.abs(residual(sol.x))) < tol:
                return sol.x
        return None

    def reachable(self, T_base_flange: np.ndarray) -> bool:
        """Whether `solve_ik` finds joint angles for the pose (deterministic: seeded restarts)."""
        return self.solve_ik(T_base_flange) is not None
