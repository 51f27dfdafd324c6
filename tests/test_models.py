"""The envs' composed scenes in the Menagerie manner: 1 s of random control raises no MuJoCo warning.

The model folders themselves (completeness, their own scenes) are tested in tests/test_model_folders.py.
"""

import mujoco
import numpy as np
import pytest

import zarm_envs
from tests.conftest import make


@pytest.mark.parametrize("env_id", zarm_envs.ENV_IDS)
def test_scene_simulates_one_second_of_noisy_control_without_warnings(env_id):
    env = make(env_id)
    env.reset(seed=0)
    model, data = env.unwrapped.model, env.unwrapped.data
    rng = np.random.default_rng(0)
    low, high = model.actuator_ctrlrange.T
    for _ in range(int(1.0 / model.opt.timestep)):
        data.ctrl[:] = rng.uniform(low, high)
        data.mocap_pos[:] += rng.normal(0.0, 0.002, size=data.mocap_pos.shape)
        mujoco.mj_step(model, data)
    assert not data.warning.number.any(), [mujoco.mjtWarning(i).name for i in np.flatnonzero(data.warning.number)]


@pytest.mark.parametrize("env_id", zarm_envs.ENV_IDS)
def test_random_episodes_raise_no_warning(env_id):
    env = make(env_id)
    rng = np.random.default_rng(1)
    for episode in range(4):
        env.reset(seed=episode)
        for _ in range(50):
            env.step(rng.uniform(-1, 1, 4).astype(np.float32))  # raises SimulationUnstableError on a warning


def test_physics_options_match_the_anchor():
    model = make("zarm_envs/FetchPush-v0").unwrapped.model
    assert model.opt.timestep == 0.002
    assert make("zarm_envs/FetchPush-v0").unwrapped.n_substeps == 20
    weld = 0
    np.testing.assert_allclose(model.eq_solref[weld], [0.02, 1.0])
    np.testing.assert_allclose(model.eq_solimp[weld][:3], [0.9, 0.95, 0.001])
    cube = model.geom("cube/box")
    assert model.body_mass[cube.bodyid[0]] == pytest.approx(2.0)
    np.testing.assert_allclose(model.geom_size[cube.id], [0.025] * 3)
    np.testing.assert_allclose(model.geom_friction[cube.id], [1, 0.005, 0.0001])
    finger = model.geom("fetch/right_finger")
    np.testing.assert_allclose(model.geom_friction[finger.id], [1, 0.05, 0.01])
    assert model.geom_condim[finger.id] == 4
    table = model.geom("table_top")
    np.testing.assert_allclose(model.geom_size[table.id], [0.25, 0.35, 0.2])
    np.testing.assert_allclose(model.body_pos[table.bodyid[0]], [1.3, 0.75, 0.2])
