"""Z-Arm S622 twin Reach, Push and PickAndPlace: the Fetch tasks' interface in the arm's dexterous workspace.

Base frame = world frame. The arm stands on a table whose top is the z = 0 plane; the tasks are centred
0.30 m in front of the base along -x (where the arm is stretched at q = 0), inside the region where the
tool-down TCP reaches every point of the workspace box (docs/twin.md, workspace).
"""

from __future__ import annotations

from functools import partial
from pathlib import Path

from zarm_envs.envs.tabletop_env import TabletopEnv, TaskSetup
from zarm_envs.robots.zarm_s622 import ZArmS622
from zarm_envs.scene import Table, TabletopScene
from zarm_envs.tasks import PickAndPlaceTask, PushTask, ReachTask
from zarm_envs.twin.camera import CameraDescription

ZARM_TABLE = Table(center=(-0.275, 0.0, -0.375), half_size=(0.425, 0.45, 0.375))
"""0.85 x 0.90 m table, top at z = 0 (the base frame's xy plane), the base 0.15 m from its +x edge."""
TASK_CENTER = (-0.30, 0.0)
"""Centre of the object and goal distributions [m, base frame]."""
WORKSPACE_LOW = (-0.42, -0.15, 0.02)
WORKSPACE_HIGH = (-0.17, 0.15, 0.24)
"""The box [m, base frame] TCP targets are clipped to; every point of it is reachable tool-down."""
_OBJECT_RANGES = {"obj_range": 0.10, "target_range": 0.10, "min_distance": 0.05}
"""Fetch's 0.15 m ranges scaled to the S622's workspace."""

TASKS = {
    "reach": TaskSetup(partial(ReachTask, target_range=0.10), (*TASK_CENTER, 0.13), ZARM_TABLE),
    "push": TaskSetup(partial(PushTask, **_OBJECT_RANGES), (*TASK_CENTER, 0.04), ZARM_TABLE),
    "pick_and_place": TaskSetup(partial(PickAndPlaceTask, **_OBJECT_RANGES, max_air_height=0.20),
                                (*TASK_CENTER, 0.135), ZARM_TABLE),
}
"""TCP starts: Push low (as Fetch's Push), the others 0.11 m above the cube's centre; lifts up to 0.20 m."""

DEFAULT_RGBD_POS = (-0.30, -0.85, 0.55)
"""Default pose of the RGB-D camera slot: 0.9 m from the task centre, looking at it from the side."""


class ZArmEnv(TabletopEnv):
    """`ZArm{Reach,Push,PickAndPlace}[Dense]-v0`: the S622 twin with the Fetch tasks' spaces.

    Arguments as `TabletopEnv`, and the robot options of `compose`. The scene's cameras include `rgbd`.
    """

    TASKS = TASKS

    def compose(
        self, setup: TaskSetup, scene: TabletopScene, camera: CameraDescription | str | Path | None = None,
        real_time: bool = False,
    ) -> tuple[ZArmS622, TabletopScene]:
        """The twin and its scene.

        Args:
            camera: the `rgbd` camera: a `CameraDescription` (pose in the base frame + intrinsics, e.g.
                `calibration.load("calibration.yaml").camera_description()`) or the path of its JSON file
                (`twin_camera.json`, written by `zarm-calibrate fit`). None: a default pose, 43.6 deg fovy.
            real_time: hold the joints to their rated speeds within each 40 ms step (see `ZArmS622`).
        """
        if not isinstance(real_time, bool):
            raise TypeError(f"real_time must be True or False, got {real_time!r}")
        add_rgbd_camera(scene, camera)
        robot = ZArmS622(start_tcp=setup.start, workspace_low=WORKSPACE_LOW, workspace_high=WORKSPACE_HIGH,
                         real_time=real_time)
        return robot, scene


def add_rgbd_camera(scene: TabletopScene, camera: CameraDescription | str | Path | None) -> None:
    """The `rgbd` camera: from a camera description (pose and intrinsics), else at `DEFAULT_RGBD_POS`."""
    if camera is None:
        scene.add_camera("rgbd", DEFAULT_RGBD_POS, (*TASK_CENTER, 0.0), fovy=43.6)
        return
    if not isinstance(camera, CameraDescription):
        camera = CameraDescription.load(camera)
    # The base frame is the world frame, so the camera's base-frame pose places it directly in the world body.
    scene.root.worldbody.add("camera", name="rgbd", **camera.mjcf_attributes())
