"""What Push, Slide and PickAndPlace share: an object on the table, placed at reset, and a goal on or above it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from dm_control import mjcf

from zarm_envs._paths import asset_path
from zarm_envs.core import GRIP_POS, GRIP_VELP, GRIPPER_STATE, GRIPPER_VEL, Task
from zarm_envs.observation import DifferencePart, Part, SiteEulerPart, sensor
from zarm_envs.scene import TabletopScene
from zarm_envs.tasks.goal_marker import add_goal_marker, move_goal_marker
from zarm_envs.tasks.options import check_point

OBJECT_POS, OBJECT_REL_POS, OBJECT_ROT = "object_pos", "object_rel_pos", "object_rot"
OBJECT_VELP, OBJECT_VELR = "object_velp", "object_velr"
FETCH_OBJECT_ORDER = (GRIP_POS, OBJECT_POS, OBJECT_REL_POS, GRIPPER_STATE, OBJECT_ROT, OBJECT_VELP, OBJECT_VELR,
                      GRIP_VELP, GRIPPER_VEL)
"""The 25-entry Fetch layout of the tasks with an object (docs/envs.md gives each slice)."""
_FREE_JOINT = "object_free"


@dataclass(frozen=True)
class TableObject:
    """A free object of `assets/objects/`: its MJCF, the name it is attached under, and its footprint.

    Attributes:
        asset: MJCF path relative to the assets folder; it defines sensors `pos`, `linvel`, `angvel` and a
            site `center`.
        prefix: the attachment name (compiled names are `<prefix>/<name>`).
        half_height: the centre's height above the surface it rests on [m].
        footprint_radius: half the object's extent on the table [m] (how close to an edge it may start).
    """

    asset: str
    prefix: str
    half_height: float
    footprint_radius: float


CUBE = TableObject("objects/cube.xml", "cube", half_height=0.025, footprint_radius=0.025)
"""The 5 cm, 2 kg cube of Push and PickAndPlace."""
PUCK = TableObject("objects/puck.xml", "puck", half_height=0.02, footprint_radius=0.025)
"""The Slide puck: 5 cm across, 4 cm high, 2 kg, low friction."""


class ObjectTask(Task):
    """An object starts at the start grip xy + U(-obj_range, obj_range)^2, at least `min_distance` away.

    The goal is the start grip position + `target_offset` + U(-target_range, target_range)^3 with z on the
    table at the object's resting height; with `air_probability` > 0 it is lifted by U(0, max_air_height)
    that often. Random draws happen in the anchor's order: object loop, goal, in-the-air draws.
    """

    uses_gripper = False
    air_probability = 0.0
    max_air_height = 0.45
    table_object = CUBE
    target_offset = (0.0, 0.0, 0.0)
    goals_in_workspace = True
    """Whether `reset(options={"goal": ...})` must lie in the robot's workspace (Slide's goals lie beyond it)."""
    observation_order = FETCH_OBJECT_ORDER
    achieved_goal_part = OBJECT_POS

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

    def observation_parts(self) -> dict[str, Part]:
        """Object position [m], object - grip [m], orientation [rad], (object - grip velocity) and object
        angular velocity, both x dt."""
        p = self.table_object.prefix
        return {
            OBJECT_POS: sensor(f"{p}/pos", 3),
            OBJECT_REL_POS: DifferencePart(OBJECT_POS, GRIP_POS),
            OBJECT_ROT: SiteEulerPart(f"{p}/center"),
            OBJECT_VELP: DifferencePart(sensor(f"{p}/linvel", 3), GRIP_VELP, per_step=True),
            OBJECT_VELR: sensor(f"{p}/angvel", 3, per_step=True),
        }

    def attach(self, scene: TabletopScene) -> None:
        self._table = scene.table
        thing = self.table_object
        model = mjcf.from_path(str(asset_path(thing.asset)))
        model.model = thing.prefix
        # Parked on the table's far corner while the robot settles; moved at every reset.
        low, _ = scene.table.xy_bounds(margin=0.05)
        scene.attach(model, pos=(low[0], low[1], scene.table.top_z + thing.half_height), free_joint=_FREE_JOINT,
                     free_joint_damping=0.01)
        add_goal_marker(scene)

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        joint = model.joint(f"{self.table_object.prefix}/{_FREE_JOINT}/")  # TabletopScene.frame_joint_name
        self._qpos = int(joint.qposadr[0])
        self._qvel = int(joint.dofadr[0])

    def after_settle(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.rest_height = float(data.qpos[self._qpos + 2])

    def object_xy_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Where the object's centre may start [m, world]: on the table, the object fully on its top."""
        return self._table.xy_bounds(margin=self.table_object.footprint_radius)

    def goal_bounds(self, workspace: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """Allowed goals: above the table top (object resting or higher), inside the robot's workspace
        where `goals_in_workspace`."""
        low, high = self.object_xy_bounds()
        low, high = np.array([*low, self.rest_height]), np.array([*high, workspace[1][2]])
        if self.goals_in_workspace:
            low, high = np.maximum(low, workspace[0]), np.minimum(high, workspace[1])
        return low, high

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
            goal += self.target_offset
            goal[2] = self.rest_height
            if self.air_probability > 0 and np_random.uniform() < self.air_probability:
                goal[2] += np_random.uniform(0, self.max_air_height)
        move_goal_marker(model, goal)
        return goal
