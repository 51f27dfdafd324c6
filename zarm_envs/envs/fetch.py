"""Fetch-equivalent Reach, Push and PickAndPlace: the anchor's table, start states and task distribution."""

from __future__ import annotations

from gymnasium.utils import EzPickle

from zarm_envs.core import RobotTaskEnv, Task
from zarm_envs.robots.fetch_gripper import FetchGripper
from zarm_envs.scene import Table, TabletopScene
from zarm_envs.tasks import PickAndPlaceTask, PushTask, ReachTask

FETCH_TABLE = Table(center=(1.3, 0.75, 0.2), half_size=(0.25, 0.35, 0.2))

START_GRIP_IN_AIR = (1.3418, 0.7491, 0.5347)
"""The anchor's settled grip position for Reach and PickAndPlace [m, world]."""
START_TARGET_ON_TABLE = (1.3631, 0.7491, 0.3347)
"""Push: the anchor commands the hand 0.2 m lower, so the fingers come to rest on the table."""

TASKS: dict[str, tuple[type[Task], tuple[float, float, float]]] = {
    "reach": (ReachTask, START_GRIP_IN_AIR),
    "push": (PushTask, START_TARGET_ON_TABLE),
    "pick_and_place": (PickAndPlaceTask, START_GRIP_IN_AIR),
}


class FetchEnv(RobotTaskEnv):
    """`zarm_envs/Fetch{Reach,Push,PickAndPlace}[Dense]-v0`.

    Args:
        task: "reach", "push" or "pick_and_place".
        reward_type: "sparse" or "dense".
        render_mode: None, "rgb_array", "depth_array" or "human".
        width, height: image size [px] for the array render modes.
        camera_name: a scene camera ("overview" by default, "front", "side", "top"), or
        camera_id: a camera index (-1 is MuJoCo's free camera).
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
    ) -> None:
        if task not in TASKS:
            raise ValueError(f"unknown task {task!r}; choose one of {sorted(TASKS)}")
        EzPickle.__init__(self, task, reward_type, render_mode, width, height, camera_name, camera_id)
        task_class, start = TASKS[task]
        super().__init__(
            robot=FetchGripper(start_target=start),
            task=task_class(reward_type=reward_type),
            scene=TabletopScene(FETCH_TABLE),
            render_mode=render_mode,
            width=width,
            height=height,
            camera_name=camera_name,
            camera_id=camera_id,
        )
