"""Robots: one file each, all implementing `zarm_envs.core.Robot`."""

from zarm_envs.robots.fetch_gripper import FetchGripper

__all__ = ["FetchGripper"]
