"""Reach: bring the gripper to a goal point in the air above the table."""

from __future__ import annotations

from typing import Any

import numpy as np

from zarm_envs.core import Task
from zarm_envs.scene import TabletopScene
from zarm_envs.tasks.goal_marker import add_goal_marker, move_goal_marker
from zarm_envs.tasks.options import check_point


class ReachTask(Task):
    """Goal = start grip position + U(-target_range, target_range)^3; achieved goal = grip position.

    Args:
        reward_type: "sparse" (-1 until within `distance_threshold`, then 0) or "dense" (-distance).
        target_range: half width of the goal box around the start grip position [m].
    """

    uses_gripper = False

    def __init__(self, reward_type: str = "sparse", target_range: float = 0.15, distance_threshold: float = 0.05):
        super().__init__(reward_type, distance_threshold)
        self.target_range = target_range

    def attach(self, scene: TabletopScene) -> None:
        add_goal_marker(scene)

    def reset(self, model, data, np_random, start_grip_pos, workspace, options: dict[str, Any]) -> np.ndarray:
        if "goal" in options:
            goal = check_point("goal", options["goal"], *workspace, "the robot's workspace")
        else:
            goal = start_grip_pos + np_random.uniform(-self.target_range, self.target_range, size=3)
        move_goal_marker(model, goal)
        return goal
