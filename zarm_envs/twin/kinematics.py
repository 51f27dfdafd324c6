"""The twin's arm alone: its home posture, joint and frame names, model file and forward kinematics.

Names are those of the robot-only MJCF (`assets/zarm_s622/zarm_s622.xml`); inside the env's scene the arm is
attached under the prefix `zarm_s622/`. The base frame is the frame of the model's `base` body, which is the
controller's base frame and the world frame of the twin's scenes.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from zarm_envs._paths import asset_path

HOME = np.radians([0.0, -90.0, 90.0, -90.0, -90.0, 0.0])
"""The `home` posture [rad] (the model's `home` keyframe, which rounds it to 4 decimals): tool axis down,
flange at (-0.342, -0.102, 0.320) m."""
JOINT_NAMES: tuple[str, ...] = tuple(f"joint{i}" for i in range(1, 7))
"""The six arm joints, base to flange."""
FLANGE_SITE = "attachment_site"
"""The flange frame: z out of the flange face (where the gripper or a calibration target is attached)."""
BASE_BODY = "base"
"""The body whose frame is the robot base frame."""


def robot_model_path() -> Path:
    """The robot-only MJCF of the Z-Arm S622 (no gripper, no scene), as shipped with zarm_envs."""
    return asset_path("zarm_s622/zarm_s622.xml")


class ForwardKinematics:
    """Flange pose in the base frame, and its Jacobian, from the six joint angles.

    Args:
        model_path: an arm MJCF with the names above; default: `robot_model_path()`.
        joint_names: the six joints, in the order of the joint vectors passed in.

    Raises:
        ValueError: a joint or the flange site is missing from the model.
    """

    def __init__(self, model_path: str | Path | None = None, joint_names: tuple[str, ...] = JOINT_NAMES) -> None:
        self.model_path = Path(robot_model_path() if model_path is None else model_path)
        self.model = mujoco.MjModel.from_xml_path(str(self.model_path))
        self.data = mujoco.MjData(self.model)
        joint_ids = []
        for name in joint_names:
            joint_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if joint_id < 0:
                raise ValueError(f"joint {name!r} not found in {self.model_path}")
            joint_ids.append(joint_id)
        self.qpos_adr = self.model.jnt_qposadr[joint_ids].astype(int)
        self.dof_adr = self.model.jnt_dofadr[joint_ids].astype(int)
        self.joint_ranges = self.model.jnt_range[joint_ids].copy()
        """(6, 2) lower and upper joint limits [rad]."""
        self.site_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, FLANGE_SITE)
        if self.site_id < 0:
            raise ValueError(f"site {FLANGE_SITE!r} not found in {self.model_path}")
        self.base_id = max(mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY), 0)

    def _set_joints(self, q: np.ndarray) -> None:
        q = np.asarray(q, float).reshape(-1)
        if q.shape != (len(self.qpos_adr),) or not np.all(np.isfinite(q)):
            raise ValueError(f"expected {len(self.qpos_adr)} finite joint angles [rad], got {q.tolist()}")
        self.data.qpos[:] = self.model.qpos0
        self.data.qpos[self.qpos_adr] = q
        mujoco.mj_kinematics(self.model, self.data)

    def _R_world_base(self) -> np.ndarray:
        return self.data.xmat[self.base_id].reshape(3, 3)

    def T_base_flange(self, q: np.ndarray) -> np.ndarray:
        """4x4 flange pose in the base frame [m] for joint angles q (6,) [rad]."""
        self._set_joints(q)
        R_wb, p_wb = self._R_world_base(), self.data.xpos[self.base_id]
        T = np.eye(4)
        T[:3, :3] = R_wb.T @ self.data.site_xmat[self.site_id].reshape(3, 3)
        T[:3, 3] = R_wb.T @ (self.data.site_xpos[self.site_id] - p_wb)
        return T

    def flange_jacobian(self, q: np.ndarray) -> np.ndarray:
        """(6, 6) Jacobian of the flange in the base frame: rows linear [m/rad] then angular [rad/rad] velocity."""
        self._set_joints(q)
        mujoco.mj_comPos(self.model, self.data)
        jac_pos, jac_rot = np.zeros((3, self.model.nv)), np.zeros((3, self.model.nv))
        mujoco.mj_jacSite(self.model, self.data, jac_pos, jac_rot, self.site_id)
        R_bw = self._R_world_base().T
        return np.vstack([R_bw @ jac_pos[:, self.dof_adr], R_bw @ jac_rot[:, self.dof_adr]])
