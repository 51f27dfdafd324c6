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
