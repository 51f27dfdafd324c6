"""Where the MJCF assets live: inside the installed package, or beside it in a source checkout."""

from __future__ import annotations

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent


def assets_dir() -> Path:
    """The `assets/` folder (shipped as `zarm_envs/assets` in the wheel)."""
    for candidate in (_PACKAGE_DIR / "assets", _PACKAGE_DIR.parent / "assets"):
        if (candidate / "scenes" / "tabletop.xml").is_file():
            return candidate
    raise FileNotFoundError(
        f"zarm_envs assets not found in {_PACKAGE_DIR / 'assets'} or {_PACKAGE_DIR.parent / 'assets'}; "
        "reinstall the package (pip install .)"
    )


def asset_path(relative: str) -> Path:
    """Absolute path of one asset file, e.g. `asset_path("objects/cube.xml")`."""
    path = assets_dir() / relative
    if not path.is_file():
        raise FileNotFoundError(f"asset {relative!r} not found under {assets_dir()}")
    return path
