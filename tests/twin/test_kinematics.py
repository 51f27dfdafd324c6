"""The twin's arm alone: HOME is the model's keyframe, forward kinematics and its Jacobian."""

import mujoco
import numpy as np
import pytest

from zarm_envs.rotations import matrix_to_rotvec
from zarm_envs.twin import FLANGE_SITE, HOME, JOINT_NAMES, ForwardKinematics, robot_model_path


@pytest.fixture(scope="module")
def fk():
    return ForwardKinematics()


def test_home_is_the_models_home_keyframe():
    model = mujoco.MjModel.from_xml_path(str(robot_model_path()))
    np.testing.assert_allclose(model.key("home").qpos, HOME, atol=5e-5)  # the keyframe rounds to 4 decimals
    assert [model.joint(i).name for i in range(model.njnt)] == list(JOINT_NAMES)
    assert model.site(FLANGE_SITE).id >= 0


def test_home_flange_pose(fk):
    T = fk.T_base_flange(HOME)
    np.testing.assert_allclose(T[:3, 3], [-0.342, -0.102, 0.320], atol=2e-3)
    np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-9)  # tool axis down
    with pytest.raises(ValueError, match="expected 6 finite joint angles"):
        fk.T_base_flange(HOME[:5])


def test_flange_jacobian_matches_finite_differences(fk):
    q = HOME + np.random.default_rng(0).uniform(-0.5, 0.5, 6)
    J = fk.flange_jacobian(q)
    T0, eps = fk.T_base_flange(q), 1e-6
    for j in range(6):
        T1 = fk.T_base_flange(q + eps * np.eye(6)[j])
        np.testing.assert_allclose(J[:3, j], (T1[:3, 3] - T0[:3, 3]) / eps, atol=1e-5)
        np.testing.assert_allclose(J[3:, j], matrix_to_rotvec(T1[:3, :3] @ T0[:3, :3].T) / eps, atol=1e-5)
