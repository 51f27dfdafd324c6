"""The Z-Arm S622 with its Z-EFG-100 gripper: Cartesian TCP deltas mapped to joints by mink IK.

The arm's base frame is the world frame of the scene (the controller's base frame), so a TCP pose in the
twin is the pose a MoveL command sends to the real arm.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
from dm_control import mjcf

from zarm_envs._paths import asset_path
from zarm_envs.core import GripperSensors, Robot
from zarm_envs.ik import CartesianController, IKResult, IKSettings
from zarm_envs.scene import TabletopScene
from zarm_envs.twin.pose import pose_to_movel

ARM = "zarm_s622"
GRIPPER = "z_efg_100"
ARM_JOINTS = tuple(f"{ARM}/joint{i}" for i in range(1, 7))
HOME = np.radians([0.0, -90.0, 90.0, -90.0, -90.0, 0.0])
"""The `home` keyframe [rad]: tool axis down, flange at (-0.342, -0.102, 0.320) m."""
MAX_JOINT_SPEEDS = (3.15, 3.15, 3.15, 3.2, 3.2, 3.2)
"""Joint speed limits [rad/s] (inferred from the FAIRINO FR3)."""
TCP_DOWN_QUAT = np.array([0.0, np.sqrt(0.5), np.sqrt(0.5), 0.0])
"""TCP orientation at `home` (w, x, y, z): tool z down, gripper y (finger travel) along world +x."""
FINGER_TRAVEL = 0.05
"""Travel of each finger [m] (stroke 0..100 mm)."""
FINGER_STEP = 0.025
"""Finger travel per unit of gripper action per control step [m] (full stroke in 2 steps, assumed)."""
_SETTLE_STEPS = 300
SERVO_PERIOD_SUBSTEPS = 2
"""Physics substeps per streamed joint set-point (4 ms; the controller streams ServoJ set-points every 8 ms)."""
_GUARDED = ("gripper", "right_finger", "left_finger")
"""Gripper bodies whose geoms IK keeps off the table (with the wrist's geoms)."""


def build_robot(rigid_fingers: bool = False) -> mjcf.RootElement:
    """The arm MJCF with the gripper attached at its flange (`attachment_site`).

    Args:
        rigid_fingers: drop the finger joints (and their actuators and sensors): the kinematic copy
            the IK uses, whose only joints are the arm's.
    """
    arm = mjcf.from_path(str(asset_path("zarm_s622/zarm_s622.xml")))
    gripper = mjcf.from_path(str(asset_path("z_efg_100/z_efg_100.xml")))
    if rigid_fingers:
        children = [*gripper.actuator.all_children(), *gripper.sensor.all_children(), *gripper.equality.all_children()]
        for element in children:
            element.remove()
        for side in ("right", "left"):
            gripper.find("joint", f"{side}_finger").remove()
    arm.find("site", "attachment_site").attach(gripper)
    return arm


def _collision_geoms(model: mujoco.MjModel, bodies: tuple[str, ...]) -> list[str]:
    """Names of the colliding geoms of the given bodies."""
    ids = {model.body(b).id for b in bodies}
    return [
        model.geom(g).name
        for g in range(model.ngeom)
        if model.geom_bodyid[g] in ids and model.geom_contype[g] and model.geom(g).name
    ]


class ZArmS622(Robot):
    """The S622 twin on a table: TCP position control with a fixed tool orientation through mink IK.

    Args:
        start_tcp: TCP position [m, base frame] the arm starts every episode at.
        workspace_low, workspace_high: the box [m, base frame] TCP targets are clipped to.
        tcp_quat: fixed TCP orientation (w, x, y, z); tool axis down by default.
        control_dt: duration of one env step [s]; the joint speeds bound the joint motion per step.
        real_time: hold the joints to their rated speeds over each step (the TCP then lags behind
            targets the real arm could not reach in `control_dt`). Off by default: each step reaches
            its target, as a MoveL executes at its own pace on the real arm.
        ik: IK tolerances and weights.
    """

    sensors = GripperSensors(
        grip_pos=f"{ARM}/{GRIPPER}/grip_pos",
        grip_linvel=f"{ARM}/{GRIPPER}/grip_linvel",
        finger_pos=(f"{ARM}/{GRIPPER}/right_finger_pos", f"{ARM}/{GRIPPER}/left_finger_pos"),
        finger_vel=(f"{ARM}/{GRIPPER}/right_finger_vel", f"{ARM}/{GRIPPER}/left_finger_vel"),
    )

    def __init__(
        self,
        start_tcp: tuple[float, float, float],
        workspace_low: tuple[float, float, float],
        workspace_high: tuple[float, float, float],
        tcp_quat: tuple[float, float, float, float] = tuple(TCP_DOWN_QUAT),
        control_dt: float = 0.04,
        real_time: bool = False,
        ik: IKSettings = IKSettings(),  # noqa: B008  (frozen dataclass: a shared default is safe)
    ) -> None:
        self.start_tcp = np.asarray(start_tcp, dtype=np.float64)
        self.workspace_low = np.asarray(workspace_low, dtype=np.float64)
        self.workspace_high = np.asarray(workspace_high, dtype=np.float64)
        quat = np.asarray(tcp_quat, dtype=np.float64)
        if quat.shape != (4,) or not np.isclose(np.linalg.norm(quat), 1.0, atol=1e-6):
            raise ValueError(f"tcp_quat must be a unit quaternion (w, x, y, z), got {tcp_quat!r}")
        self.tcp_quat = quat / np.linalg.norm(quat)  # unit to rounding, whatever the input's last digits
        self._movel_angles = pose_to_movel(np.zeros(3), quat)[3:]  # the orientation is fixed
        if not (np.all(self.start_tcp >= self.workspace_low) and np.all(self.start_tcp <= self.workspace_high)):
            raise ValueError(f"start_tcp {self.start_tcp} lies outside the workspace box")
        self.ik_settings, self.control_dt, self.real_time = ik, control_dt, real_time
        self.block_gripper = True
        self.last_ik: IKResult | None = None
        self.last_target = self.start_tcp.copy()

    # ------------------------------------------------------------------ composition
    def attach(self, scene: TabletopScene, block_gripper: bool) -> None:
        self.block_gripper = block_gripper
        self._table = scene.table
        scene.attach(build_robot())

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        # The servos' velocity gains are stiff: integrate them implicitly (the Fetch scenes keep Euler).
        model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        self._arm_qpos = np.array([model.jnt_qposadr[model.joint(j).id] for j in ARM_JOINTS])
        self._arm_act = np.array([model.actuator(f"{ARM}/actuator{i}").id for i in range(1, 7)])
        self._arm_vel_act = np.array([model.actuator(f"{ARM}/velocity{i}").id for i in range(1, 7)])
        for ids in (self._arm_act, self._arm_vel_act):  # `simulate` writes set-points through slices
            if not np.array_equal(ids, np.arange(ids[0], ids[0] + 6)):
                raise ValueError(f"the arm's actuators must be contiguous in the model, got ids {ids}")
        self._position_ctrl = slice(self._arm_act[0], self._arm_act[0] + 6)
        self._velocity_ctrl = slice(self._arm_vel_act[0], self._arm_vel_act[0] + 6)
        self._q_start_of_step = np.zeros(6)
        self._last_joint_step = np.zeros(6)
        fingers = [f"{ARM}/{GRIPPER}/{side}_finger" for side in ("right", "left")]
        self._finger_qpos = np.array([model.jnt_qposadr[model.joint(f).id] for f in fingers])
        self._finger_act = np.array([model.actuator(f"{ARM}/{GRIPPER}/fingers").id])
        self._tcp_site = model.site(f"{ARM}/{GRIPPER}/tcp").id
        self.controller = self._build_controller(self.control_dt)
        self._joint_step_budget = np.asarray(MAX_JOINT_SPEEDS) * self.control_dt

    def _build_controller(self, control_dt: float) -> CartesianController:
        """mink on a kinematic copy of the robot and the table (no objects), built from the same MJCF."""
        ik_scene = TabletopScene(self._table)
        ik_scene.attach(build_robot(rigid_fingers=True))
        ik_model = ik_scene.compile()
        guarded = _collision_geoms(ik_model, tuple(f"{ARM}/{GRIPPER}/{b}" for b in _GUARDED))
        guarded += _collision_geoms(ik_model, (f"{ARM}/wrist2", f"{ARM}/wrist3"))
        controller = CartesianController(
            ik_model,
            tcp_site=f"{ARM}/{GRIPPER}/tcp",
            arm_joints=ARM_JOINTS,
            max_joint_speeds=MAX_JOINT_SPEEDS,
            control_dt=control_dt,
            posture=HOME,
            guarded_geoms=guarded,
            obstacle_geoms=["table_top"],
            settings=self.ik_settings,
        )
        controller.collision_free_above = self._collision_free_height(controller, guarded)
        return controller

    def _collision_free_height(self, controller: CartesianController, guarded: list[str]) -> dict[str, float]:
        """For each guarded geom, the TCP height above which it cannot reach the detection band over the table.

        With the fixed tool orientation the gripper hangs the same way everywhere: each geom's bounding
        sphere at the start pose gives its lowest point relative to the TCP (a 1 cm margin covers the
        orientation error of the IK iterates).
        """
        q = self.start_joint_positions_with(controller)
        tcp_z = controller.tcp_position(q)[2]
        model, data = controller.model, controller.configuration.data
        margin = self.ik_settings.collision_detection_distance + 0.01
        heights = {}
        for name in guarded:
            geom = model.geom(name).id
            reach_below_tcp = tcp_z - (data.geom_xpos[geom][2] - model.geom_rbound[geom])
            heights[name] = self._table.top_z + reach_below_tcp + margin
        return heights

    # ------------------------------------------------------------------ episode
    def start_joint_positions(self) -> np.ndarray:
        """Arm joint positions [rad] that put the TCP at `start_tcp` with the fixed orientation."""
        return self.start_joint_positions_with(self.controller)

    def start_joint_positions_with(self, controller: CartesianController) -> np.ndarray:
        """`start_joint_positions` solved by the given controller."""
        result = controller.solve(
            HOME, self.start_tcp, self.tcp_quat, max_iterations=200, speed_limit="none", tolerance=1e-6
        )
        if result.position_error > 1e-4:
            raise ValueError(f"start_tcp {self.start_tcp} is not reachable (IK error {result.position_error:.4f} m)")
        return result.q

    def go_to_start(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        q = self.start_joint_positions()
        data.qpos[self._arm_qpos] = q
        data.ctrl[self._arm_act] = q
        data.ctrl[self._arm_vel_act] = 0.0
        self._q_start_of_step = q.copy()
        data.qpos[self._finger_qpos] = 0.0
        data.ctrl[self._finger_act] = 0.0
        mujoco.mj_step(model, data, nstep=_SETTLE_STEPS)

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._q_start_of_step = data.ctrl[self._arm_act].copy()
        self._last_joint_step = np.zeros(6)
        self.last_ik = None
        self.last_target = self.start_tcp.copy()

    def step(
        self, model: mujoco.MjModel, data: mujoco.MjData, displacement: np.ndarray, gripper: float, n_substeps: int
    ) -> None:
        self.apply_action(data, displacement, gripper)
        self.simulate(model, data, n_substeps)

    def apply_action(self, data: mujoco.MjData, displacement: np.ndarray, gripper: float) -> None:
        # As the Fetch tasks: the target is the current TCP shifted by the delta, clipped to the workspace.
        target = (data.site_xpos[self._tcp_site] + displacement).clip(self.workspace_low, self.workspace_high)
        # Seed from the commanded joints (data.ctrl), not the measured ones.
        speed_limit = "step" if self.real_time else "iteration"
        self.last_ik = self.controller.solve(data.ctrl[self._arm_act], target, self.tcp_quat, speed_limit=speed_limit)
        self.last_target = target
        self._q_start_of_step = data.ctrl[self._arm_act].copy()
        data.ctrl[self._arm_act] = self.last_ik.q  # `simulate` streams the way there
        if not self.block_gripper:
            # As Fetch's gripper: the set-point moves from the current travel, so holding -1 squeezes.
            travel = data.qpos[self._finger_qpos[0]] + gripper * FINGER_STEP
            data.ctrl[self._finger_act] = np.clip(travel, 0.0, FINGER_TRAVEL)

    def simulate(self, model: mujoco.MjModel, data: mujoco.MjData, n_substeps: int) -> None:
        """Stream this step's joint target as a linear ramp, one set-point per servo period.

        Each set-point carries the ramp's velocity as feed-forward, except the last, which holds the
        target at zero velocity so the arm settles on it.
        """
        position, velocity = data.ctrl[self._position_ctrl], data.ctrl[self._velocity_ctrl]
        q0, q1 = self._q_start_of_step, position.copy()
        periods = max(1, n_substeps // SERVO_PERIOD_SUBSTEPS)
        joint_step = q1 - q0
        ramp = q0 + (np.arange(1, periods + 1) / periods)[:, None] * joint_step
        np.divide(joint_step, n_substeps * model.opt.timestep, out=velocity)
        for i in range(periods - 1):
            position[:] = ramp[i]
            mujoco.mj_step(model, data, nstep=SERVO_PERIOD_SUBSTEPS)
        position[:] = q1
        velocity[:] = 0.0
        mujoco.mj_step(model, data, nstep=n_substeps - SERVO_PERIOD_SUBSTEPS * (periods - 1))
        self._q_start_of_step = q1
        self._last_joint_step = joint_step

    def _speed_ratio(self) -> float:
        """Largest joint motion of the last step over what the joint's rated speed allows in one step."""
        return float((np.abs(self._last_joint_step) / self._joint_step_budget).max())

    def info(self, data: mujoco.MjData) -> dict[str, Any]:
        """Joint positions, the commanded TCP pose (m + wxyz, and MoveL mm + ZYX deg), the IK residual."""
        ik = self.last_ik
        return {
            "joint_pos": data.qpos[self._arm_qpos].copy(),
            "joint_cmd": data.ctrl[self._arm_act].copy(),
            "tcp_target_pos": self.last_target.copy(),
            "tcp_target_quat": self.tcp_quat.copy(),
            "movel_pose": np.concatenate([self.last_target * 1000.0, self._movel_angles]),
            "ik_residual": 0.0 if ik is None else ik.position_error,
            "ik_iterations": 0 if ik is None else ik.iterations,
            "joint_speed_ratio": self._speed_ratio(),
        }
