"""The arm + gripper model file is what the envs compose, and its tabletop scene is the envs' table."""

import importlib.util
from pathlib import Path

import mujoco
import numpy as np
import pytest

from tests.conftest import make
from zarm_envs._paths import asset_path
from zarm_envs.envs.zarm import ZARM_TABLE
from zarm_envs.robots.zarm_s622 import HOME, build_robot

MODEL = "zarm_s622/zarm_s622_z_efg_100.xml"
SCENE = "zarm_s622/scene_tabletop.xml"
_NAMED = {
    mujoco.mjtObj.mjOBJ_BODY: "nbody", mujoco.mjtObj.mjOBJ_JOINT: "njnt", mujoco.mjtObj.mjOBJ_GEOM: "ngeom",
    mujoco.mjtObj.mjOBJ_SITE: "nsite", mujoco.mjtObj.mjOBJ_MESH: "nmesh", mujoco.mjtObj.mjOBJ_MATERIAL: "nmat",
    mujoco.mjtObj.mjOBJ_ACTUATOR: "nu", mujoco.mjtObj.mjOBJ_SENSOR: "nsensor", mujoco.mjtObj.mjOBJ_EQUALITY: "neq",
    mujoco.mjtObj.mjOBJ_EXCLUDE: "nexclude", mujoco.mjtObj.mjOBJ_KEY: "nkey",
}
"""The named element kinds of the model and their counts in MjModel."""


def _generator():
    script = Path(__file__).resolve().parents[1] / "scripts" / "generate_zarm_s622_assets.py"
    spec = importlib.util.spec_from_file_location("generate_zarm_s622_assets", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _names(model: mujoco.MjModel) -> dict[str, list[str]]:
    """Every element's name by kind; dm_control's placeholders for unnamed elements read as ""."""
    return {
        count: ["" if "//unnamed_" in (n := mujoco.mj_id2name(model, kind, i) or "") else n
                for i in range(getattr(model, count))]
        for kind, count in _NAMED.items()
    }


def _composed_by_the_envs() -> mujoco.MjModel:
    robot = build_robot()
    return mujoco.MjModel.from_xml_string(robot.to_xml_string(), robot.get_assets())


def test_model_file_is_the_generated_one():
    assert asset_path(MODEL).read_text() == _generator().composed_model_xml(), (
        "stale: run `python -m scripts.generate_zarm_s622_assets --model-only`"
    )


def test_model_file_compiles_to_the_model_the_envs_compose():
    from_file = mujoco.MjModel.from_xml_path(str(asset_path(MODEL)))
    composed = _composed_by_the_envs()
    compared = 0
    for field in dir(from_file):
        value = getattr(from_file, field)
        if field.startswith(("_", "name_", "names")) or field == "mesh_pathadr" or not isinstance(value, np.ndarray):
            continue  # name and path addresses move with the placeholder names; everything else must be equal
        np.testing.assert_array_equal(value, getattr(composed, field), err_msg=field)
        compared += 1
    assert compared > 400  # every size, position, mass, range, gain, mesh vertex, ... of the model
    assert _names(from_file) == _names(composed)


@pytest.mark.parametrize("relative", [MODEL, SCENE])
def test_model_files_load_from_any_working_directory(relative, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    model = mujoco.MjModel.from_xml_path(str(asset_path(relative)))
    assert model.nmesh == 7 and model.nu == 13


def test_tabletop_scene_is_the_envs_table_and_physics():
    scene = mujoco.MjModel.from_xml_path(str(asset_path(SCENE)))
    env_model = make("ZArmPickAndPlace-v0").unwrapped.model
    table = scene.geom("table_top")
    np.testing.assert_array_equal(scene.geom_size[table.id], ZARM_TABLE.half_size)
    np.testing.assert_array_equal(scene.body_pos[table.bodyid[0]], ZARM_TABLE.center)
    np.testing.assert_array_equal(scene.geom_size[table.id], env_model.geom_size[env_model.geom("table_top").id])
    floor_pos = env_model.geom_pos[env_model.geom("floor").id]
    np.testing.assert_array_equal(scene.geom_pos[scene.geom("floor").id], floor_pos)
    assert scene.opt.timestep == env_model.opt.timestep
    assert scene.opt.integrator == env_model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


def test_home_keyframe_puts_the_tcp_where_the_envs_do():
    scene = mujoco.MjModel.from_xml_path(str(asset_path(SCENE)))
    data = mujoco.MjData(scene)
    mujoco.mj_resetDataKeyframe(scene, data, scene.key("home").id)
    mujoco.mj_forward(scene, data)
    env = make("ZArmReach-v0").unwrapped
    env_data = mujoco.MjData(env.model)
    for i, joint in enumerate(f"zarm_s622/joint{j}" for j in range(1, 7)):
        env_data.qpos[env.model.jnt_qposadr[env.model.joint(joint).id]] = HOME[i]
    mujoco.mj_forward(env.model, env_data)
    tcp = data.site_xpos[scene.site("z_efg_100/tcp").id]
    np.testing.assert_allclose(tcp, env_data.site_xpos[env.model.site("zarm_s622/z_efg_100/tcp").id], atol=1e-4)
    assert tcp[2] == pytest.approx(0.10, abs=1e-3)  # 0.32 m flange height less the 0.22 m TCP offset
