"""Observation semantics: what each slice of the Fetch layout means."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.conftest import OBJECT_IDS, fixed_actions, grip_site, make
from zarm_envs.rotations import euler_xyz_from_matrix


@pytest.mark.parametrize("env_id", OBJECT_IDS)
def test_object_slices(env_id):
    env = make(env_id)
    obs, _ = env.reset(seed=1)
    data = env.unwrapped.data
    for action in fixed_actions(30, seed=3):
        o = obs["observation"]
        np.testing.assert_allclose(o[6:9], o[3:6] - o[0:3], atol=1e-15)
        np.testing.assert_array_equal(obs["achieved_goal"], o[3:6])
        np.testing.assert_allclose(o[3:6], data.site(f"{env.unwrapped.task.table_object.prefix}/center").xpos, atol=1e-12)
        np.testing.assert_allclose(o[0:3], data.site(grip_site(env_id)).xpos, atol=1e-12)
        obs, *_ = env.step(action)


def test_reach_achieved_goal_is_grip_position():
    env = make("zarm_envs/FetchReach-v0")
    obs, _ = env.reset(seed=2)
    for action in fixed_actions(10):
        obs, *_ = env.step(action)
        np.testing.assert_array_equal(obs["achieved_goal"], obs["observation"][0:3])


def test_velocities_are_per_step_displacements():
    """Velocity slices are velocities x dt: the displacement over one step at constant velocity.

    A cube thrown through the air keeps its horizontal velocity, so there the equality is exact;
    vertically it falls, and the difference is gravity's share, g dt^2 / 2.
    """
    env = make("zarm_envs/FetchPickAndPlace-v0")
    inner = env.unwrapped
    env.reset(seed=0)
    qpos, qvel = inner.task._qpos, inner.task._qvel
    inner.data.qpos[qpos : qpos + 3] = [1.2, 0.9, 0.75]
    inner.data.qvel[qvel : qvel + 6] = [0.3, -0.2, 0.5, 0.0, 0.0, 0.0]
    obs, *_ = env.step(np.zeros(4, np.float32))
    for _ in range(3):
        o = obs["observation"]
        cube_pos, cube_vel = o[3:6].copy(), o[14:17] + o[20:23]
        obs, *_ = env.step(np.zeros(4, np.float32))
        displacement = obs["observation"][3:6] - cube_pos
        np.testing.assert_allclose(cube_vel[:2], displacement[:2], rtol=1e-3)  # joint damping 0.01
        gravity_drop = 0.5 * 9.81 * inner.dt**2
        assert abs(cube_vel[2] - displacement[2] - gravity_drop) < 0.1 * gravity_drop


@pytest.mark.parametrize("env_id", ["zarm_envs/FetchReach-v0", "zarm_envs/FetchPickAndPlace-v0"])
def test_grip_velocity_is_in_metres_per_step(env_id):
    """During steady commanded motion the grip velocity slice is about the per-step displacement.

    Not equal: the hand speeds up and slows down within each step as the mocap is re-anchored.
    """
    env = make(env_id)
    obs, _ = env.reset(seed=0)
    vel = slice(5, 8) if "Reach" in env_id else slice(20, 23)
    action = np.array([0.3, -0.2, 0.25, 0.0], np.float32)
    for _ in range(8):
        obs, *_ = env.step(action)
    for _ in range(5):
        before = obs["observation"][0:3].copy()
        obs, *_ = env.step(action)
        np.testing.assert_allclose(obs["observation"][vel], obs["observation"][0:3] - before, rtol=0.35)


def test_object_velocity_is_relative_to_the_gripper_and_scaled_by_dt():
    env = make("zarm_envs/FetchPickAndPlace-v0")
    obs, _ = env.reset(seed=0)
    for action in fixed_actions(5):
        obs, *_ = env.step(action)
    inner = env.unwrapped
    dt = inner.dt
    assert dt == pytest.approx(0.04)
    o, s = obs["observation"], inner.data.sensordata
    cube_vel = s[inner.model.sensor("cube/linvel").adr[0] :][:3]
    grip_vel = s[inner.model.sensor("fetch/grip_linvel").adr[0] :][:3]
    np.testing.assert_allclose(o[14:17], (cube_vel - grip_vel) * dt, atol=1e-15)
    np.testing.assert_allclose(o[20:23], grip_vel * dt, atol=1e-15)
    angvel = s[inner.model.sensor("cube/angvel").adr[0] :][:3]
    np.testing.assert_allclose(o[17:20], angvel * dt, atol=1e-15)


def test_euler_convention_is_intrinsic_xyz():
    rng = np.random.default_rng(0)
    for angles in rng.uniform([-np.pi, -1.5, -np.pi], [np.pi, 1.5, np.pi], size=(200, 3)):
        matrix = Rotation.from_euler("XYZ", angles).as_matrix()
        np.testing.assert_allclose(euler_xyz_from_matrix(matrix.ravel()), angles, atol=1e-12)
    # Gimbal lock: the first angle is set to zero and the rotation is still reproduced.
    locked = Rotation.from_euler("XYZ", [0.3, np.pi / 2, 0.2]).as_matrix()
    a, b, c = euler_xyz_from_matrix(locked.ravel())
    assert a == 0.0
    np.testing.assert_allclose(Rotation.from_euler("XYZ", [a, b, c]).as_matrix(), locked, atol=1e-7)


def test_object_orientation_slice_follows_the_cube():
    env = make("zarm_envs/FetchPush-v0")
    env.reset(seed=0)
    inner = env.unwrapped
    obs = inner._observation()
    np.testing.assert_allclose(obs["observation"][11:14], 0.0, atol=1e-3)  # resting flat
    xmat = inner.data.site("cube/center").xmat
    np.testing.assert_allclose(
        obs["observation"][11:14], Rotation.from_matrix(xmat.reshape(3, 3)).as_euler("XYZ"), atol=1e-9
    )
