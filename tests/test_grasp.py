"""Grasps that must hold: the scripted grasp-and-lift (zarm_envs.scripted_grasp) on the twin and the Fetch port."""

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import zarm_envs  # noqa: F401
from zarm_envs import scripted_grasp


@pytest.mark.parametrize("offset_cm", [(0.0, 0.0, 0.0), (1.0, -1.0, 0.0), (-1.0, 1.0, 1.0)])
def test_twin_holds_a_grasp_within_1_cm_of_the_centre_through_a_slow_lift(offset_cm):
    env = gym.make("ZArmPickAndPlace-v0")
    for seed in range(3):
        outcome = scripted_grasp.grasp_trial(env, seed, np.array(offset_cm) * 1e-2, lift_speed=0.4)
        assert outcome.held and not outcome.touched, (seed, offset_cm)


def test_fetch_port_holds_a_centred_grasp_through_a_full_speed_lift():
    env = gym.make("zarm_envs/FetchPickAndPlace-v0")
    for seed in range(3):
        assert scripted_grasp.grasp_trial(env, seed, np.zeros(3), lift_speed=1.0).held, seed


def test_cube_tilt_reads_zero_at_rest_and_90_degrees_on_a_side():
    env = gym.make("ZArmPickAndPlace-v0")
    env.reset(seed=0)
    assert scripted_grasp.cube_tilt_deg(env) < 1.0
    data, model = env.unwrapped.data, env.unwrapped.model
    joint = next(j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE)  # the cube's
    address = model.jnt_qposadr[joint]
    data.qpos[address + 3:address + 7] = [np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0]  # 90 degrees about x
    mujoco.mj_forward(model, data)
    assert scripted_grasp.cube_tilt_deg(env) == pytest.approx(90.0, abs=1e-6)
