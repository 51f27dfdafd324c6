"""The goal marker: a red sphere on a static body, moved to the goal at every reset (render only).

A static body, not a world site: MuJoCo computes world-body site positions only at compile time.
"""

from __future__ import annotations

import mujoco
import numpy as np

from zarm_envs.scene import TabletopScene

GOAL_SITE = "goal"


def add_goal_marker(scene: TabletopScene) -> None:
    """Add the goal marker site to the scene's world body."""
    body = scene.root.worldbody.add("body", name=GOAL_SITE)
    body.add("site", name=GOAL_SITE, type="sphere", size=[0.02], rgba=[1, 0, 0, 1], group=0)


def move_goal_marker(model: mujoco.MjModel, goal: np.ndarray) -> None:
    """Place the goal marker at `goal` [m, world]."""
    model.body_pos[model.body(GOAL_SITE).id] = goal


def check_point(name: str, value, low: np.ndarray, high: np.ndarray, what: str) -> np.ndarray:
    """`value` as a float array inside [low, high], or an InvalidOptionError saying the allowed range."""
    from zarm_envs.errors import InvalidOptionError

    point = np.asarray(value, dtype=np.float64)
    if point.shape != low.shape:
        raise InvalidOptionError(f"reset option {name!r} must have {low.size} values, got {value!r}")
    if not np.isfinite(point).all() or (point < low).any() or (point > high).any():
        raise InvalidOptionError(
            f"reset option {name!r} = {point.tolist()} is outside {what}: "
            f"allowed range {np.round(low, 4).tolist()} .. {np.round(high, 4).tolist()}"
        )
    return point
