"""Slide: hit a low-friction puck so that it slides to a goal on the table, beyond the arm's reach."""

from zarm_envs.tasks.object_task import PUCK, ObjectTask


class SlideTask(ObjectTask):
    """Puck at the start grip xy + U(-0.1, 0.1)^2 (at least 0.1 m away); goal at the start grip + (0.4, 0, 0)
    + U(-0.3, 0.3)^3 with z at the puck's resting height (Fetch v4's FetchSlide); gripper blocked.

    The goal may lie anywhere on the table, beyond the robot's workspace: the puck must be struck, not carried.
    """

    uses_gripper = False
    air_probability = 0.0
    table_object = PUCK
    target_offset = (0.4, 0.0, 0.0)
    goals_in_workspace = False

    def __init__(self, reward_type: str = "sparse", obj_range: float = 0.1, target_range: float = 0.3,
                 min_distance: float = 0.1, distance_threshold: float = 0.05) -> None:
        super().__init__(reward_type, obj_range, target_range, min_distance, distance_threshold)
