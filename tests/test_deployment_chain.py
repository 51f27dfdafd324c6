"""The seed paper's deployment chain, composed from our parts: a cube seen by the calibrated camera is mapped
into the base frame, the twin is reset with it, a trained policy acts, and each step's TCP target comes out
as the controller's MoveL pose."""

import numpy as np
import pytest

from calibration.result import Calibration
from calibration.transforms import invert
from zarm_envs.trainer import TrainConfig
from zarm_envs.trainer.goal_env import make_env
from zarm_envs.trainer.loop import train
from zarm_envs.trainer.policy import load_policy
from zarm_envs.twin import movel_to_pose


def _camera_looking_down_at(centre_base: np.ndarray, height_m: float) -> np.ndarray:
    """T_base_camera of an OpenCV optical frame (z forward) looking straight down from above ``centre_base``."""
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # camera x = base x, camera z = -base z
    T[:3, 3] = centre_base + [0.0, 0.0, height_m]
    return T


def test_camera_point_to_twin_reset_to_policy_to_movel(tmp_path):
    train(TrainConfig(env="ZArmPush-v0", epochs=1, cycles_per_epoch=1, updates_per_cycle=2, batch_size=16,
                      hidden=(16,), buffer_size=1000, n_test_episodes=0, run_dir=str(tmp_path), tensorboard=False,
                      progress_bar=False))
    policy = load_policy(tmp_path)
    cal = Calibration(T_base_camera=_camera_looking_down_at(np.array([-0.30, 0.0, 0.0]), 0.9),
                      T_flange_target=np.eye(4), K=[[600, 0, 320], [0, 600, 240], [0, 0, 1]], D=np.zeros(5),
                      width=640, height=480)
    cube_base = np.array([-0.27, 0.04, 0.025])  # the cube centre at rest on the table
    cube_camera = (invert(cal.T_base_camera) @ np.r_[cube_base, 1.0])[:3]  # what the camera would measure

    seen = cal.camera_to_base(cube_camera[None])[0]
    np.testing.assert_allclose(seen, cube_base, atol=1e-12)
    env = make_env(policy.env_id, **policy.env_kwargs)
    obs, _ = env.reset(seed=0, options={"object_pos": seen[:2], "goal": [-0.33, -0.03, 0.025]})
    np.testing.assert_allclose(obs["achieved_goal"][:2], cube_base[:2], atol=1e-3)  # the twin holds the cube there

    robot = env.unwrapped.robot
    for _ in range(3):
        obs, _, _, _, info = env.step(policy(obs))
        position, quat = movel_to_pose(info["movel_pose"])
        np.testing.assert_allclose(position, robot.last_plan.tcp_target, atol=1e-9)  # this step's TCP target
        tool = robot.tcp_quat / np.linalg.norm(robot.tcp_quat)  # the constant is unit to 2e-9 only
        assert abs(abs(np.dot(quat, tool)) - 1.0) < 1e-12  # ... with the fixed tool-down orientation
    env.close()
    with pytest.raises(ValueError, match=r"points must be \(N, 3\)"):
        cal.camera_to_base(cube_camera)  # one point without the batch axis is refused, not broadcast
