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
