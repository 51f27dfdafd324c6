"""Fetch-like robot: a parallel gripper pulled by a mocap weld, as the Fetch v4 arm's hand is.

The Fetch arm itself is not modelled: in the anchor the hand follows the mocap through the weld and the
arm only adds its reach limits, which `workspace_low`/`workspace_high` stand in for.
"""

from __future__ import annotations

import mujoco
import numpy as np
from dm_control import mjcf

from zarm_envs._paths import asset_path
from zarm_envs.core import GripperSensors, Robot
from zarm_envs.scene import TabletopScene

_PREFIX = "fetch"
_GRIP_BELOW_HAND = 0.02
"""The grip site is this far [m] below the hand body origin (see fetch_gripper.xml)."""
_WELD_SOLREF = (0.02, 1.0)
_WELD_SOLIMP = (0.9, 0.95, 0.001)
_SETTLE_STEPS = 200


class FetchGripper(Robot):
    """The Fetch v4 hand: mocap-weld position control with a fixed downward orientation.

    Args:
        start_target: where the grip site is commanded [m, world] while the start state settles.
            A target below the table top leaves the fingers resting on it (the anchor's Push start).
        robot_offset: where the (unmodelled) arm stands relative to the Reach/Push/PickAndPlace scenes [m];
            the workspace box moves with it.
    """

    sensors = GripperSensors(
        grip_pos=f"{_PREFIX}/grip_pos",
        grip_linvel=f"{_PREFIX}/grip_linvel",
        finger_pos=(f"{_PREFIX}/right_finger_pos", f"{_PREFIX}/left_finger_pos"),
        finger_vel=(f"{_PREFIX}/right_finger_vel", f"{_PREFIX}/left_finger_vel"),
    )
    WORKSPACE_LOW = (1.0, 0.35, 0.3)
    WORKSPACE_HIGH = (1.75, 1.15, 1.0)
    """The box [m, world] the hand target is clipped to: what the Fetch arm reaches over its table."""

    def __init__(
        self, start_target: tuple[float, float, float], robot_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    ) -> None:
        self.start_target = np.asarray(start_target, dtype=np.float64)
        if self.start_target.shape != (3,):
            raise ValueError(f"start_target must be 3 numbers, got {start_target!r}")
        offset = np.asarray(robot_offset, dtype=np.float64)
        self.workspace_low = np.add(self.WORKSPACE_LOW, offset)
        self.workspace_high = np.add(self.WORKSPACE_HIGH, offset)
        self.block_gripper = True

    def attach(self, scene: TabletopScene, block_gripper: bool) -> None:
        self.block_gripper = block_gripper
        model = mjcf.from_path(str(asset_path("fetch_gripper/fetch_gripper.xml")))
        model.model = _PREFIX
        hand_pos = self.start_target + [0.0, 0.0, _GRIP_BELOW_HAND]
        scene.attach(model, pos=tuple(hand_pos), free_joint="hand_free")
        mocap = scene.root.worldbody.add("body", name="hand_mocap", mocap=True, pos=hand_pos.tolist())
        mocap.add("geom", type="box", size=[0.005] * 3, rgba=[0, 0.5, 0, 0.5], contype=0, conaffinity=0, group=5)
        scene.root.equality.add(
            "weld",
            name="hand_weld",
            body1=mocap,
            body2=model.find("body", "hand"),  # the body with the mass (the frame has none)
            relpose=[0, 0, 0, 1, 0, 0, 0],
            solref=_WELD_SOLREF,
            solimp=_WELD_SOLIMP,
        )

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._mocap = int(model.body("hand_mocap").mocapid[0])
        self._hand_body = model.body(f"{_PREFIX}/hand").id
        self._finger_qpos = np.array(
            [model.jnt_qposadr[model.joint(f"{_PREFIX}/{n}_finger").id] for n in ("right", "left")]
        )
        self._finger_act = np.array([model.actuator(f"{_PREFIX}/{n}_finger").id for n in ("right", "left")])

    def go_to_start(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        data.mocap_pos[self._mocap] = self.start_target + [0.0, 0.0, _GRIP_BELOW_HAND]
        data.mocap_quat[self._mocap] = (1.0, 0.0, 0.0, 0.0)
        data.ctrl[self._finger_act] = 0.0
        mujoco.mj_step(model, data, nstep=_SETTLE_STEPS)

    def step(
        self, model: mujoco.MjModel, data: mujoco.MjData, displacement: np.ndarray, gripper: float, n_substeps: int
    ) -> None:
        # As the anchor: re-anchor the mocap on the hand's current pose, then shift it by the delta.
        target = data.xpos[self._hand_body] + displacement
        data.mocap_pos[self._mocap] = target.clip(self.workspace_low, self.workspace_high)
        if not self.block_gripper:
            # Position servo target = current finger position + command (clipped to ctrlrange): bang-bang.
            data.ctrl[self._finger_act] = data.qpos[self._finger_qpos] + gripper
        mujoco.mj_step(model, data, nstep=n_substeps)
        if self.block_gripper:
            # As the anchor's step callback: a blocked gripper's fingers are put back shut after every
            # control step (positions only; their velocities stay as the physics left them).
            data.qpos[self._finger_qpos] = 0.0
            mujoco.mj_forward(model, data)
