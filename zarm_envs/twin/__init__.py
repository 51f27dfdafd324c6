"""The real-robot side of the twin: the controller's pose convention (MoveL)."""

from zarm_envs.twin.pose import movel_to_pose, pose_to_movel

__all__ = ["movel_to_pose", "pose_to_movel"]
