"""What Push and PickAndPlace share: a cube on the table, placed at reset, and a goal on or above it."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
from dm_control import mjcf

from zarm_envs._paths import asset_path
from zarm_envs.core import ObjectSensors, Task
from zarm_envs.scene import TabletopScene
from zarm_envs.tasks.goal_marker import add_goal_marker, move_goal_marker
from zarm_envs.tasks.options import check_point

_PREFIX = "cube"
_HALF = 0.025
_FREE_JOINT = "cube_free"


class CubeTask(Task):
    """A 5 cm cube starts at the start grip xy + U(-obj_range, obj_range)^2, at least `min_distance` away.

    The goal is the start grip position + U(-target_range, target_range)^3 with z on the table at the
    cube's resting height; with `air_probability` > 0 it is lifted by U(0, max_air_height) that often.
    Random draws happen in the anchor's order: object loop, goal, in-the-air draws.
    """

    has_object = True
    uses_gripper = False
    air_probability = 0.0
    max_air_height = 0.45
    object_sensors = ObjectSensors(
        pos=f"{_PREFIX}/pos", linvel=f"{_PREFIX}/linvel", angvel=f"{_PREFIX}/angvel", site=f"{_PREFIX}/center"
    )

    def __init__(
        self,
        reward_type: str = "sparse",
        obj_range: float = 0.15,
        target_range: float = 0.15,
        min_distance: float = 0.1,
        distance_threshold: float = 0.05,
        max_air_height: float | None = None,
    ) -> None:
        super().__init__(reward_type, distance_threshold)
        self.obj_range, self.target_range, self.min_distance = obj_range, target_range, min_distance
        if max_air_height is not None:
            self.max_air_height = max_air_height
        self.rest_height = np.nan

    @property
    def option_keys(self) -> frozenset[str]:
        return frozenset({"goal", "object_pos"})

    def attach(self, scene: TabletopScene) -> None:
        self._table = scene.table
        cube = mjcf.from_path(str(asset_path("objects/cube.xml")))
        cube.model = _PREFIX
        # Parked on the table's far corner while the robot settles; moved at every reset.
        low, _ = scene.table.xy_bounds(margin=0.05)
        scene.attach(cube, pos=(low[0], low[1], scene.table.top_z + _HALF), free_joint=_FREE_JOINT,
                     free_joint_damping=0.01)
        add_goal_marker(scene)

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        joint = model.joint(f"{_PREFIX}/{_FREE_JOINT}/")  # TabletopScene.frame_joint_name
        self._qpos = int(joint.qposadr[0])
        self._qvel = int(joint.dofadr[0])

    def after_settle(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.rest_height = float(data.qpos[self._qpos + 2])

    def object_xy_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Where a cube centre may start [m, world]: on the table, the cube fully on its top."""
        return self._table.xy_bounds(margin=_HALF)

    def goal_bounds(self, workspace: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """Allowed goals: above the table top (cube resting or higher) and inside the robot's workspace."""
        low, high = self.object_xy_bounds()
        return (np.maximum([*low, self.rest_height], workspace[0]), np.minimum([*high, workspace[1][2]], workspace[1]))

    def reset(self, model, data, np_random, start_grip_pos, workspace, options: dict[str, Any]) -> np.ndarray:
        if "object_pos" in options:
            value = np.asarray(options["object_pos"], dtype=np.float64)
            low, high = self.object_xy_bounds()
            if value.shape == (3,):
                z = [self.rest_height - 1e-3], [self.rest_height + 1e-3]
                check_point("object_pos", value, np.r_[low, z[0]], np.r_[high, z[1]], "the table top at rest height")
            object_xy = check_point("object_pos", value[:2] if value.shape == (3,) else value, low, high, "the table top")
        else:
            object_xy = start_grip_pos[:2].copy()
            while np.linalg.norm(object_xy - start_grip_pos[:2]) < self.min_distance:
                object_xy = start_grip_pos[:2] + np_random.uniform(-self.obj_range, self.obj_range, size=2)
        data.qpos[self._qpos : self._qpos + 2] = object_xy

        if "goal" in options:
            goal = check_point("goal", options["goal"], *self.goal_bounds(workspace), "the table's airspace")
        else:
            goal = start_grip_pos + np_random.uniform(-self.target_range, self.target_range, size=3)
            goal[2] = self.rest_height
            if self.air_probability > 0 and np_random.uniform() < self.air_probability:
                goal[2] += np_random.uniform(0, self.max_air_height)
        move_goal_marker(model, goal)
        return goal
