"""A scripted grasp-and-lift trial for the PickAndPlace envs: close the gripper at an offset from the cube, lift.

For one reset seed and one offset of the grip point from the cube's centre, `grasp_trial` opens the gripper
above the offset point, comes down to it, closes for 5 steps, lifts 8 cm at a given speed and waits 5 steps.
The cube counts as held if it is then more than 5 cm above its rest height and within 3 cm of the grip point.
It drives any env with the Fetch observation layout (grip 0:3, cube 3:6) and a body named "cube".
"""

from __future__ import annotations

from typing import NamedTuple

import gymnasium as gym
import numpy as np

from zarm_envs.scripted import move_towards

LIFT = 0.08
"""How far the trial lifts the grip point above the offset point [m]."""
HELD_HEIGHT = 0.05
"""A held cube ends more than this above its rest height [m]."""
HELD_DISTANCE = 0.03
"""A held cube ends within this distance of the grip point [m]."""
TOUCHED = 0.005
"""The open fingers touched the cube if it moved more than this on the way down [m]."""
TILTED_DEG = 30.0
"""A lost cube tilted if its z axis left the vertical by more than this after the close [deg]."""
ACTION_STEP = 0.05
"""Grip displacement of a unit action per axis [m] (Fetch's action scale)."""


class GraspOutcome(NamedTuple):
    """What one grasp-and-lift trial did."""

    held: bool
    """The cube is in the gripper after the lift."""
    touched: bool
    """The open fingers moved the cube on the way down."""
    lost_tilted: bool
    """The cube was lost and had tilted by more than TILTED_DEG at some step after the close."""


def cube_tilt_deg(env: gym.Env) -> float:
    """Angle [deg] between the cube's z axis and the world's z axis."""
    model, data = env.unwrapped.model, env.unwrapped.data
    ids = [b for b in range(model.nbody) if model.body(b).name.split("/")[-1] == "cube"]
    if len(ids) != 1:
        raise ValueError(f"expected one body named cube, found {len(ids)}")
    return float(np.degrees(np.arccos(np.clip(data.xmat[ids[0]][8], -1.0, 1.0))))


def grasp_trial(env: gym.Env, seed: int, offset: np.ndarray, lift_speed: float) -> GraspOutcome:
    """Reset with `seed`, grasp at the cube's centre + `offset` [m] and lift at `lift_speed` (|action| per axis).

    Args:
        env: A PickAndPlace env (Fetch observation layout, a body named "cube").
        seed: The reset seed.
        offset: Grip point minus cube centre at the close [m, world], shape (3,).
        lift_speed: Largest |action| per axis during the lift (1 = ACTION_STEP per step).
    """
    obs, _ = env.reset(seed=seed)
    rest = obs["observation"][3:6].copy()
    point = rest + offset
    tilts = [0.0]

    def run(target: np.ndarray, gripper: float, steps: int, speed: float = 1.0, until: float = 0.0) -> None:
        nonlocal obs
        for _ in range(steps):
            grip = obs["observation"][0:3]
            if until and np.linalg.norm(target - grip) < until:
                return
            obs, *_ = env.step(move_towards(grip, target, gripper, speed))
            tilts.append(cube_tilt_deg(env))

    run(point + [0.0, 0.0, 0.06], 1.0, 20, until=0.005)
    run(point, 1.0, 10, until=0.003)
    touched = bool(np.linalg.norm(obs["observation"][3:6] - rest) > TOUCHED)
    del tilts[1:]
    run(point, -1.0, 5)
    run(point + [0.0, 0.0, LIFT], -1.0, int(np.ceil(LIFT / (ACTION_STEP * lift_speed))) + 2, speed=lift_speed)
    run(point + [0.0, 0.0, LIFT], -1.0, 5)
    o = obs["observation"]
    held = bool(o[5] > rest[2] + HELD_HEIGHT and np.linalg.norm(o[3:6] - o[0:3]) < HELD_DISTANCE)
    return GraspOutcome(held, touched, not held and max(tilts) > TILTED_DEG)
