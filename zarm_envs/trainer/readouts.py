"""Readouts of a stored episode for diagnostics: was the object carried, and what did the policy do meanwhile.

An episode is the trainer's dict with "obs" (T + 1, obs_dim) in the Fetch observation layout (0:3 grip point,
3:6 object position [m]) and "actions" (T, 4).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

RAISE_CM = 2.0
"""An object more than this above its start height [cm] is raised."""
HELD_CM = 3.0
"""An object centre within this distance of the grip point [cm] is in the gripper."""


class CarryReadout(NamedTuple):
    """Whether and how an episode carried its object."""

    carried: bool
    """The object was held aloft (raised and in the gripper) at some step."""
    lost: bool
    """After it was first held aloft, it left the gripper at a later step."""
    held_actions: np.ndarray
    """The actions of the steps at which it was held aloft, shape (n, 4)."""


def carrying(episode: dict[str, np.ndarray]) -> CarryReadout:
    """Held aloft at some step (more than RAISE_CM above its start height and within HELD_CM of the grip point),
    lost after that (at a later step more than HELD_CM from the grip point), and the held steps' actions."""
    grip, cube = episode["obs"][:, 0:3], episode["obs"][:, 3:6]
    near = np.linalg.norm(cube - grip, axis=1) < HELD_CM * 1e-2
    held = near & (cube[:, 2] > cube[0, 2] + RAISE_CM * 1e-2)
    if not held.any():
        return CarryReadout(False, False, np.empty((0, 4)))
    first = int(np.argmax(held))
    return CarryReadout(True, bool((~near[first:]).any()), episode["actions"][held[:-1]])
