"""Grasps that must hold: the scripted grasp-and-lift of benchmarks/grasp_basin.py on the twin and the Fetch port."""

import importlib.util
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import zarm_envs  # noqa: F401

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "grasp_basin.py"
_spec = importlib.util.spec_from_file_location("grasp_basin", _PATH)
grasp_basin = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(grasp_basin)


@pytest.mark.parametrize("offset_cm", [(0.0, 0.0, 0.0), (1.0, -1.0, 0.0), (-1.0, 1.0, 1.0)])
def test_twin_holds_a_grasp_within_1_cm_of_the_centre_through_a_slow_lift(offset_cm):
    env = gym.make("ZArmPickAndPlace-v0")
    for seed in range(3):
        held, touched, _ = grasp_basin.grasp_trial(env, seed, np.array(offset_cm) * 1e-2, lift_speed=0.4)
        assert held and not touched, (seed, offset_cm)


def test_fetch_port_holds_a_centred_grasp_through_a_full_speed_lift():
    env = gym.make("zarm_envs/FetchPickAndPlace-v0")
    for seed in range(3):
        held, _, _ = grasp_basin.grasp_trial(env, seed, np.zeros(3), lift_speed=1.0)
        assert held, seed


def test_cube_tilt_reads_zero_at_rest_and_90_degrees_on_a_side():
    env = gym.make("ZArmPickAndPlace-v0")
    env.reset(seed=0)
    assert grasp_basin.cube_tilt_deg(env) < 1.0
    data, model = env.unwrapped.data, env.unwrapped.model
    joint = next(j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE)  # the cube's
    address = model.jnt_qposadr[joint]
    data.qpos[address + 3:address + 7] = [np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0]  # 90 degrees about x
    mujoco.mj_forward(model, data)
    assert grasp_basin.cube_tilt_deg(env) == pytest.approx(90.0, abs=1e-6)
