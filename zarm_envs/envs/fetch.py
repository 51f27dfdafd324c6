"""Fetch-equivalent Reach, Push, Slide and PickAndPlace: the anchor's tables, start states and task distributions."""

from __future__ import annotations

from zarm_envs.envs.tabletop_env import TabletopEnv, TaskSetup
from zarm_envs.robots.fetch_gripper import FetchGripper
from zarm_envs.scene import Table, TabletopScene
from zarm_envs.tasks import PickAndPlaceTask, PushTask, ReachTask, SlideTask

FETCH_TABLE = Table(center=(1.3, 0.75, 0.2), half_size=(0.25, 0.35, 0.2))
SLIDE_TABLE = Table(center=(1.32441906, 0.75018422, 0.2), half_size=(0.625, 0.45, 0.2), friction=(0.1, 0.005, 0.0001))
"""FetchSlide's long, low-friction table (1.25 x 0.9 m, top at z = 0.40 m)."""

START_GRIP_IN_AIR = (1.3418, 0.7491, 0.5347)
"""The anchor's settled grip position for Reach and PickAndPlace [m, world]."""
START_TARGET_ON_TABLE = (1.3631, 0.7491, 0.3347)
"""Push: the anchor commands the hand 0.2 m lower, so the fingers come to rest on the table."""
START_TARGET_SLIDE = (1.01327, 0.74915, 0.3147)
"""Slide: the anchor's arm stands 0.355 m further back and commands the hand 0.02 m lower than Push."""
SLIDE_ROBOT_OFFSET = (-0.355, 0.0, 0.0)
"""Where the anchor's robot base stands in FetchSlide relative to the other tasks (x = 0.05 instead of 0.405)."""

TASKS = {
    "reach": TaskSetup(lambda reward: ReachTask(reward_type=reward), START_GRIP_IN_AIR, FETCH_TABLE),
    "push": TaskSetup(lambda reward: PushTask(reward_type=reward), START_TARGET_ON_TABLE, FETCH_TABLE),
    "slide": TaskSetup(lambda reward: SlideTask(reward_type=reward), START_TARGET_SLIDE, SLIDE_TABLE, SLIDE_ROBOT_OFFSET),
    "pick_and_place": TaskSetup(lambda reward: PickAndPlaceTask(reward_type=reward), START_GRIP_IN_AIR, FETCH_TABLE),
}


class FetchEnv(TabletopEnv):
    """`zarm_envs/Fetch{Reach,Push,Slide,PickAndPlace}[Dense]-v0` (arguments: see `TabletopEnv`)."""

    TASKS = TASKS

    def compose(self, setup: TaskSetup, scene: TabletopScene) -> tuple[FetchGripper, TabletopScene]:
        return FetchGripper(start_target=setup.start, robot_offset=setup.robot_offset), scene
