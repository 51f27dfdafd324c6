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
from zarm_envs.ik import CartesianController, IKSettings
from zarm_envs.robots.step_plan import StepPlan, linear_ramp
from zarm_envs.scene import TabletopScene
from zarm_envs.twin.kinematics import HOME
from zarm_envs.twin.pose import pose_to_movel

ARM = "zarm_s622"
GRIPPER = "z_efg_100"
ARM_JOINTS = tuple(f"{ARM}/joint{i}" for i in range(1, 7))
MAX_JOINT_SPEEDS = (3.15, 3.15, 3.15, 3.2, 3.2, 3.2)
"""Joint speed limits [rad/s] (inferred from the FAIRINO FR3)."""
TCP_DOWN_QUAT = np.array([0.0, np.sqrt(0.5), np.sqrt(0.5), 0.0])
"""TCP orientation at `home` (w, x, y, z): tool z down, gripper y (finger travel) along world +x."""
FINGER_TRAVEL = 0.05
"""Travel of each finger [m] (stroke 0..100 mm)."""
FINGER_STEP = 0.025
"""Finger travel per unit of gripper action per control step [m] (full stroke in 2 steps, assumed)."""
_SETTLE_STEPS = 300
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
        self.last_plan: StepPlan | None = None
        """The plan of the last control step (None before the first step of an episode)."""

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
        for ids in (self._arm_act, self._arm_vel_act):  # `execute` writes set-points through slices
            if not np.array_equal(ids, np.arange(ids[0], ids[0] + 6)):
                raise ValueError(f"the arm's actuators must be contiguous in the model, got ids {ids}")
        self._position_ctrl = slice(self._arm_act[0], self._arm_act[0] + 6)
        self._velocity_ctrl = slice(self._arm_vel_act[0], self._arm_vel_act[0] + 6)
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
        data.qpos[self._finger_qpos] = 0.0
        data.ctrl[self._finger_act] = 0.0
        mujoco.mj_step(model, data, nstep=_SETTLE_STEPS)

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.last_plan = None

    def step(
        self, model: mujoco.MjModel, data: mujoco.MjData, displacement: np.ndarray, gripper: float, n_substeps: int
    ) -> None:
        plan = self.plan_step(data, displacement, gripper)
        self.execute(model, data, plan, n_substeps)
        self.last_plan = plan

    def plan_step(self, data: mujoco.MjData, displacement: np.ndarray, gripper: float) -> StepPlan:
        """IK's plan for one control step: the TCP shifted by `displacement` [m], gripper action in [-1, 1]."""
        # As the Fetch tasks: the target is the current TCP shifted by the delta, clipped to the workspace.
        target = (data.site_xpos[self._tcp_site] + displacement).clip(self.workspace_low, self.workspace_high)
        # Seed from the commanded joints (the servos' set-point), not the measured ones.
        joint_start = data.ctrl[self._position_ctrl].copy()
        speed_limit = "step" if self.real_time else "iteration"
        ik = self.controller.solve(joint_start, target, self.tcp_quat, speed_limit=speed_limit)
        finger_setpoint = None
        if not self.block_gripper:
            # As Fetch's gripper: the set-point moves from the current travel, so holding -1 squeezes.
            travel = data.qpos[self._finger_qpos[0]] + gripper * FINGER_STEP
            finger_setpoint = float(np.clip(travel, 0.0, FINGER_TRAVEL))
        return StepPlan(joint_start, ik.q, finger_setpoint, ik, target)

    def execute(self, model: mujoco.MjModel, data: mujoco.MjData, plan: StepPlan, n_substeps: int) -> None:
        """Stream `plan` to the servos over `n_substeps` physics substeps.

        The joints follow `linear_ramp`; a servo profile (e.g. jerk-limited) replaces it here.
        """
        if plan.finger_setpoint is not None:
            data.ctrl[self._finger_act] = plan.finger_setpoint
        setpoints = linear_ramp(plan.joint_start, plan.joint_target, n_substeps, model.opt.timestep)
        position, velocity = data.ctrl[self._position_ctrl], data.ctrl[self._velocity_ctrl]
        for joint_position, joint_velocity, substeps in zip(*setpoints):
            position[:] = joint_position
            velocity[:] = joint_velocity
            mujoco.mj_step(model, data, nstep=substeps)

    def _speed_ratio(self) -> float:
        """Largest joint motion of the last step over what the joint's rated speed allows in one step."""
        if self.last_plan is None:
            return 0.0
        joint_step = self.last_plan.joint_target - self.last_plan.joint_start
        return float((np.abs(joint_step) / self._joint_step_budget).max())

    def info(self, data: mujoco.MjData) -> dict[str, Any]:
        """Joint positions, the commanded TCP pose (m + wxyz, and MoveL mm + ZYX deg), the IK residual."""
        plan = self.last_plan
        target = self.start_tcp if plan is None else plan.tcp_target
        return {
            "joint_pos": data.qpos[self._arm_qpos].copy(),
            "joint_cmd": data.ctrl[self._arm_act].copy(),
            "tcp_target_pos": target.copy(),
            "tcp_target_quat": self.tcp_quat.copy(),
            "movel_pose": np.concatenate([target * 1000.0, self._movel_angles]),
            "ik_residual": 0.0 if plan is None else plan.ik.position_error,
            "ik_iterations": 0 if plan is None else plan.ik.iterations,
            "joint_speed_ratio": self._speed_ratio(),
        }
