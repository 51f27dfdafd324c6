"""The real-robot side of the twin: the controller's pose convention (MoveL), the arm's home posture and
forward kinematics, and the description of a calibrated camera."""

from zarm_envs.twin.camera import CameraDescription
from zarm_envs.twin.kinematics import FLANGE_SITE, HOME, JOINT_NAMES, ForwardKinematics, robot_model_path
from zarm_envs.twin.pose import movel_to_pose, pose_to_movel

__all__ = [
    "FLANGE_SITE", "HOME", "JOINT_NAMES", "CameraDescription", "ForwardKinematics", "movel_to_pose", "pose_to_movel",
    "robot_model_path",
]
