"""Goal tasks: one file each, all implementing `zarm_envs.core.Task`."""

from zarm_envs.tasks.pick_and_place import PickAndPlaceTask
from zarm_envs.tasks.push import PushTask
from zarm_envs.tasks.reach import ReachTask
from zarm_envs.tasks.slide import SlideTask

__all__ = ["PickAndPlaceTask", "PushTask", "ReachTask", "SlideTask"]
