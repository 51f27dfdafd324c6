"""Z-Arm S622 twin Reach, Push and PickAndPlace: the Fetch tasks' interface in the arm's dexterous workspace.

Base frame = world frame. The arm stands on a table whose top is the z = 0 plane; the tasks are centred
0.30 m in front of the base along -x (where the arm is stretched at q = 0), inside the region where the
tool-down TCP reaches every point of the workspace box (see the README's workspace section).
"""

from __future__ import annotations

from gymnasium.utils import EzPickle

from zarm_envs.core import RobotTaskEnv, Task
from zarm_envs.robots.zarm_s622 import ZArmS622
from zarm_envs.scene import Table, TabletopScene
from zarm_envs.tasks import PickAndPlaceTask, PushTask, ReachTask

ZARM_TABLE = Table(center=(-0.275, 0.0, -0.375), half_size=(0.425, 0.45, 0.375))
"""0.85 x 0.90 m table, top at z = 0 (the base frame's xy plane), the base 0.15 m from its +x edge."""
TASK_CENTER = (-0.30, 0.0)
"""Centre of the object and goal distributions [m, base frame]."""
WORKSPACE_LOW = (-0.42, -0.15, 0.02)
WORKSPACE_HIGH = (-0.17, 0.15, 0.24)
"""The box [m, base frame] TCP targets are clipped to; every point of it is reachable tool-down."""

START_TCP = {
    "reach": (TASK_CENTER[0], TASK_CENTER[1], 0.13),
    "push": (TASK_CENTER[0], TASK_CENTER[1], 0.04),
    "pick_and_place": (TASK_CENTER[0], TASK_CENTER[1], 0.135),
}
"""TCP start positions [m]: Push starts low (as Fetch's Push), the others 0.11 m above the cube's centre."""


def make_task(task: str, reward_type: str) -> Task:
    """The task with ranges scaled to the S622's workspace (Fetch: 0.15 m ranges, lifts up to 0.45 m)."""
    if task == "reach":
        return ReachTask(reward_type=reward_type, target_range=0.10)
    kwargs = {"reward_type": reward_type, "obj_range": 0.10, "target_range": 0.10, "min_distance": 0.05}
    if task == "push":
        return PushTask(**kwargs)
    return PickAndPlaceTask(**kwargs, max_air_height=0.20)


class ZArmEnv(RobotTaskEnv):
    """`ZArm{Reach,Push,PickAndPlace}[Dense]-v0`: the S622 twin with the Fetch tasks' spaces.

    Args:
        task: "reach", "push" or "pick_and_place".
        reward_type: "sparse" or "dense".
        render_mode: None, "rgb_array", "depth_array" or "human".
        width, height: image size [px] for the array render modes.
        camera_name: a scene camera ("overview" by default, "front", "side", "top", "rgbd"), or
        camera_id: a camera index (-1 is MuJoCo's free camera).
        calibration: path of a `calibration.yaml` (zarm-calibrate fit); the `rgbd` camera is placed at its
            T_base_camera with its intrinsics. Without it, `rgbd` sits at a default pose.
        real_time: hold the joints to their rated speeds within each 40 ms step (see `ZArmS622`).
    """

    def __init__(
        self,
        task: str = "reach",
        reward_type: str = "sparse",
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera_name: str | None = None,
        camera_id: int | None = None,
        calibration: str | None = None,
        real_time: bool = False,
    ) -> None:
        if task not in START_TCP:
            raise ValueError(f"unknown task {task!r}; choose one of {sorted(START_TCP)}")
        EzPickle.__init__(
            self, task, reward_type, render_mode, width, height, camera_name, camera_id, calibration, real_time
        )
        scene = TabletopScene(ZARM_TABLE)
        add_rgbd_camera(scene, calibration)
        super().__init__(
            robot=ZArmS622(
                start_tcp=START_TCP[task], workspace_low=WORKSPACE_LOW, workspace_high=WORKSPACE_HIGH, real_time=real_time
            ),
            task=make_task(task, reward_type),
            scene=scene,
            render_mode=render_mode,
            width=width,
            height=height,
            camera_name=camera_name,
            camera_id=camera_id,
        )


DEFAULT_RGBD_POS = (-0.30, -0.85, 0.55)
"""Default pose of the RGB-D camera slot: 0.9 m from the task centre, looking at it from the side."""


def add_rgbd_camera(scene: TabletopScene, calibration: str | None) -> None:
    """The `rgbd` camera: from a calibration file (pose and intrinsics), else at `DEFAULT_RGBD_POS`."""
    if calibration is None:
        scene.add_camera("rgbd", DEFAULT_RGBD_POS, (*TASK_CENTER, 0.0), fovy=43.6)
        return
    from calibration import load  # optional extra: opencv, scipy, pyyaml

    # The base frame is the world frame, so T_base_camera places the camera directly in the world body.
    scene.root.worldbody.add("camera", name="rgbd", **load(calibration).mujoco_camera().mjcf_attributes())
