"""Model folders in the Menagerie manner: each is complete, and each of its scenes survives noisy control."""

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from zarm_envs._paths import assets_dir

MODEL_FOLDERS = ("zarm_s622", "z_efg_100", "fetch_gripper")
"""Folders of one model each (`objects/` and `scenes/` hold the envs' shared parts)."""
SCENES = sorted(str(p.relative_to(assets_dir())) for f in MODEL_FOLDERS for p in (assets_dir() / f).glob("scene*.xml"))


@pytest.mark.parametrize("model", MODEL_FOLDERS)
def test_model_folder_is_complete(model):
    folder = assets_dir() / model
    for name in (f"{model}.xml", "scene.xml", f"{model}.png", "README.md", "LICENSE", "CHANGELOG.md"):
        assert (folder / name).is_file(), f"{folder} lacks {name}"
    changelog = (folder / "CHANGELOG.md").read_text()
    assert re.search(r"^## \d{4}-\d{2}-\d{2}$", changelog, re.MULTILINE), f"{model}/CHANGELOG.md has no dated entry"
    assert "Apache License" in (folder / "LICENSE").read_text()


@pytest.mark.parametrize("model", MODEL_FOLDERS)
def test_readme_lists_every_file_of_its_folder(model):
    folder = assets_dir() / model
    readme = (folder / "README.md").read_text()
    for entry in sorted(folder.iterdir()):
        listed = f"`{entry.name}/`" if entry.is_dir() else f"`{entry.name}`"
        assert listed in readme, f"{folder / 'README.md'} does not list {listed}"


@pytest.mark.parametrize("model", ["zarm_s622", "z_efg_100"])
def test_twin_readme_gives_every_number_a_status(model):
    readme = (assets_dir() / model / "README.md").read_text()
    assert "| status |" in readme and "assumed" in readme


def test_zarm_s622_meshes_are_present():
    for mesh in ("base", "shoulder", "upper_arm", "forearm", "wrist1", "wrist2", "wrist3"):
        assert (assets_dir() / "zarm_s622" / "assets" / f"{mesh}.stl").is_file()


def test_every_mjcf_asset_compiles_alone():
    paths = sorted(Path(assets_dir()).rglob("*.xml"))
    assert len(paths) >= 10
    for path in paths:
        mujoco.MjModel.from_xml_path(str(path))


@pytest.mark.parametrize("scene", SCENES)
def test_scene_simulates_one_second_of_noisy_control_without_warnings(scene):
    model = mujoco.MjModel.from_xml_path(str(assets_dir() / scene))
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    rng = np.random.default_rng(0)
    low, high = model.actuator_ctrlrange.T
    for _ in range(int(1.0 / model.opt.timestep)):
        data.ctrl[:] = rng.uniform(low, high)
        mujoco.mj_step(model, data)
    assert not data.warning.number.any(), [mujoco.mjtWarning(i).name for i in np.flatnonzero(data.warning.number)]
    assert np.isfinite(data.qpos).all()
