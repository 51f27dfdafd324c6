"""zarm-envs: Gymnasium goal environments on MuJoCo (Fetch-equivalent tasks, Z-Arm S622 twin).

Importing the package registers every id in `ENV_IDS` with Gymnasium.
"""

import os as _os

# Headless rendering: MuJoCo and dm_control read MUJOCO_GL when first imported.
if "MUJOCO_GL" not in _os.environ and not (_os.environ.get("DISPLAY") or _os.environ.get("WAYLAND_DISPLAY")):
    _os.environ["MUJOCO_GL"] = "egl"

from gymnasium.envs.registration import register as _register

__version__ = "0.1.0"

MAX_EPISODE_STEPS = 50

_TASKS = {"Reach": "reach", "Push": "push", "Slide": "slide", "PickAndPlace": "pick_and_place"}

ENV_IDS: list[str] = []
"""Every id registered on import; tests iterate over it."""

_ROBOTS = {
    "zarm_envs/Fetch{task}{reward}-v0": ("zarm_envs.envs.fetch:FetchEnv", tuple(_TASKS)),
    "ZArm{task}{reward}-v0": ("zarm_envs.envs.zarm:ZArmEnv", ("Reach", "Push", "PickAndPlace")),
}
"""Id pattern -> entry point of each robot (Fetch-equivalent hand, Z-Arm S622 twin) and its tasks."""

for _pattern, (_entry_point, _names) in _ROBOTS.items():
    for _name in _names:
        _task = _TASKS[_name]
        for _suffix, _reward in (("", "sparse"), ("Dense", "dense")):
            _id = _pattern.format(task=_name, reward=_suffix)
            _register(
                id=_id,
                entry_point=_entry_point,
                kwargs={"task": _task, "reward_type": _reward},
                max_episode_steps=MAX_EPISODE_STEPS,
            )
            ENV_IDS.append(_id)

__all__ = ["ENV_IDS", "MAX_EPISODE_STEPS", "__version__"]
