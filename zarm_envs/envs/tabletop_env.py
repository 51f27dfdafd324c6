"""One constructor for every robot: a robot's env class is a spec table of task setups plus `compose`."""

from __future__ import annotations

import inspect
from abc import abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from gymnasium.utils import EzPickle

from zarm_envs.core import Robot, RobotTaskEnv, Task
from zarm_envs.rendering import RenderSettings
from zarm_envs.scene import Table, TabletopScene


@dataclass(frozen=True)
class TaskSetup:
    """How one robot sets up one task.

    Attributes:
        make_task: reward_type -> the task, with its ranges for this robot.
        start: the grip/TCP position [m, world] the robot starts every episode at (or is pulled to).
        table: the table of this task's scene.
        robot_offset: where the robot stands relative to its usual place [m] (FetchSlide's arm stands back).
    """

    make_task: Callable[[str], Task]
    start: tuple[float, float, float]
    table: Table
    robot_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


class TabletopEnv(RobotTaskEnv):
    """A goal env of one robot on a table; subclasses give `TASKS` and `compose`.

    Args:
        task: a key of the subclass's `TASKS` ("reach", "push", ...).
        reward_type: "sparse" or "dense".
        render_mode: None, "rgb_array", "depth_array" or "human".
        width, height: image size [px] for the array render modes.
        camera_name: a scene camera ("overview" by default, "front", "side", "top"), or
        camera_id: a camera index (-1 is MuJoCo's free camera).
        **robot_options: the robot's own options (see the subclass's `compose`).
    """

    TASKS: ClassVar[Mapping[str, TaskSetup]]

    def __init__(
        self,
        task: str = "reach",
        reward_type: str = "sparse",
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera_name: str | None = None,
        camera_id: int | None = None,
        **robot_options: Any,
    ) -> None:
        render = RenderSettings(render_mode, width, height, camera_name, camera_id)  # checked before building
        if task not in self.TASKS:
            raise ValueError(f"unknown task {task!r}; choose one of {sorted(self.TASKS)}")
        accepted = set(inspect.signature(self.compose).parameters) - {"setup", "scene"}
        if set(robot_options) - accepted:
            raise TypeError(f"{type(self).__name__} got unknown option(s) {sorted(set(robot_options) - accepted)}; "
                            f"its robot options are {sorted(accepted)}")
        EzPickle.__init__(self, task=task, reward_type=reward_type, render_mode=render_mode, width=width,
                          height=height, camera_name=camera_name, camera_id=camera_id, **robot_options)
        setup = self.TASKS[task]
        robot, scene = self.compose(setup, TabletopScene(setup.table), **robot_options)
        super().__init__(robot=robot, task=setup.make_task(reward_type), scene=scene, render=render)

    @abstractmethod
    def compose(self, setup: TaskSetup, scene: TabletopScene, **robot_options: Any) -> tuple[Robot, TabletopScene]:
        """The robot for `setup`, and the scene with anything the robot adds (e.g. cameras)."""
