"""The wheel ships the MJCF assets: envs build from an unpacked wheel, outside the source tree."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_wheel_contains_assets_and_envs_build_from_it(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path / "dist"), str(ROOT)],
        check=True,
    )
    wheel = next((tmp_path / "dist").glob("zarm_envs-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    for asset in ("zarm_envs/assets/scenes/tabletop.xml", "zarm_envs/assets/fetch_gripper/fetch_gripper.xml",
                  "zarm_envs/assets/objects/cube.xml", "zarm_envs/py.typed"):
        assert asset in names
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    check = (
        "import gymnasium as gym, zarm_envs, zarm_envs._paths as p; "
        f"assert zarm_envs.__file__.startswith({str(site)!r}), zarm_envs.__file__; "
        f"assert str(p.assets_dir()).startswith({str(site)!r}); "
        "env = gym.make('zarm_envs/FetchPickAndPlace-v0'); env.reset(seed=0); print('ok')"
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    out = subprocess.run([sys.executable, "-c", check], cwd=elsewhere, env=env, capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
