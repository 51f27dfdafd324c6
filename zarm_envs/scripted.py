"""Hand-written controllers for Reach, Push, Slide and PickAndPlace that act on the observation alone.

They need only numpy and read the Fetch observation layout, so the same code drives our envs, the
Z-Arm twin and the anchor (gymnasium-robotics Fetch v4) in the equivalence benchmark.
"""

from __future__ import annotations

import numpy as np

_GAIN = 1.0 / 0.03
"""Action per metre of position error: full speed beyond about 3 cm (one step at |a| = 1)."""
_CUBE_HALF = 0.025
_CLEARANCE = 0.06


def move_towards(grip: np.ndarray, target: np.ndarray, gripper: float, speed: float = 1.0) -> np.ndarray:
    """A Fetch-layout action that moves the grip towards ``target``, each axis at most ``speed``."""
    action = np.empty(4, dtype=np.float32)
    action[:3] = np.clip((target - grip) * _GAIN, -speed, speed)
    action[3] = gripper
    return action


def reach_action(obs: dict[str, np.ndarray]) -> np.ndarray:
    """Move the grip straight to the goal."""
    return move_towards(obs["observation"][0:3], obs["desired_goal"], 0.0)


def push_action(obs: dict[str, np.ndarray]) -> np.ndarray:
    """Go behind the cube (seen from the goal), come down, and push it along the line to the goal."""
    o = obs["observation"]
    grip, cube, goal = o[0:3], o[3:6], obs["desired_goal"]
    to_goal = goal[:2] - cube[:2]
    distance = np.linalg.norm(to_goal)
    if distance < 0.015:
        return move_towards(grip, grip, 0.0)
    u = to_goal / distance
    rel = grip[:2] - cube[:2]
    along = rel @ u
    lateral = rel - along * u
    low_z, high_z = cube[2] - 0.005, cube[2] + _CLEARANCE
    behind = cube[:2] - u * (_CUBE_HALF + 0.035)
    aligned = along < -0.03 and np.linalg.norm(lateral) < 0.012
    if aligned and grip[2] < cube[2] + 0.02:
        # Push along the line through the cube centre, slowing down as the cube nears the goal.
        step = float(np.clip(0.4 * distance, 0.004, 0.012))
        target_xy = grip[:2] + u * step - lateral
        return move_towards(grip, np.array([*target_xy, low_z]), 0.0)
    if np.linalg.norm(grip[:2] - behind) < 0.015:
        return move_towards(grip, np.array([*behind, low_z]), 0.0)  # come down behind the cube
    if grip[2] < cube[2] + 0.04 and np.linalg.norm(rel) < 0.09:
        return move_towards(grip, np.array([*grip[:2], high_z]), 0.0)  # lift clear of the cube first
    return move_towards(grip, np.array([*behind, high_z]), 0.0)


_SLIDE_DECELERATION = 0.1 * 9.81
"""Deceleration [m/s^2] of a puck sliding on the Slide table (friction 0.1)."""
_DT = 0.04


def slide_action(obs: dict[str, np.ndarray]) -> np.ndarray:
    """Get behind the puck (seen from the goal), then push it along the line to the goal until its speed
    carries it the rest of the way (v^2 / 2a = remaining distance), then let go."""
    o = obs["observation"]
    grip, puck, goal = o[0:3], o[3:6], obs["desired_goal"]
    to_goal = goal[:2] - puck[:2]
    distance = np.linalg.norm(to_goal)
    u = to_goal / max(distance, 1e-9)
    puck_velocity = (o[14:16] + o[20:22]) / _DT  # (puck - grip) x dt + grip x dt
    speed = float(np.linalg.norm(puck_velocity))
    if distance < 0.02 or (speed > 0.05 and speed**2 / (2 * _SLIDE_DECELERATION) >= distance - 0.01):
        return move_towards(grip, grip, 0.0)  # the puck slides on by itself (or is there)
    rel = grip[:2] - puck[:2]
    along = rel @ u
    lateral = rel - along * u
    low_z, high_z = puck[2] - 0.005, puck[2] + _CLEARANCE
    behind = puck[:2] - u * 0.06
    if along < -0.03 and np.linalg.norm(lateral) < 0.01 and grip[2] < puck[2] + 0.02:
        # Touch the puck gently (a fast hit bounces it off the line), then push it faster and faster.
        pace = 0.25 if np.linalg.norm(rel) > 0.04 and speed < 0.05 else 1.0
        return move_towards(grip, np.array([*(grip[:2] + u * 0.05 - lateral), low_z]), 0.0, speed=pace)
    if np.linalg.norm(grip[:2] - behind) < 0.015:
        return move_towards(grip, np.array([*behind, low_z]), 0.0)  # come down behind the puck
    if grip[2] < puck[2] + 0.04 and np.linalg.norm(rel) < 0.09:
        return move_towards(grip, np.array([*grip[:2], high_z]), 0.0)  # lift clear of the puck first
    return move_towards(grip, np.array([*behind, high_z]), 0.0)


def pick_and_place_action(obs: dict[str, np.ndarray]) -> np.ndarray:
    """Open above the cube, descend, close, then carry the cube to the goal."""
    o = obs["observation"]
    grip, cube, fingers, goal = o[0:3], o[3:6], o[9:11], obs["desired_goal"]
    rel = cube - grip
    width = fingers.sum()
    near = np.linalg.norm(rel[:2]) < 0.01 and abs(rel[2]) < 0.008
    # Holding: the fingers (travel 0 = shut) have closed to about the cube's width, around the cube.
    holding = 0.6 * 2 * _CUBE_HALF < width < 2 * _CUBE_HALF + 0.002 and np.linalg.norm(rel) < 0.03
    if holding:
        # Carry to the goal, gently (a jerk at full speed makes the heavy cube slip out).
        return move_towards(grip, goal, -1.0, speed=0.4 if cube[2] > _CUBE_HALF + 0.02 else 0.2)
    if near:
        return move_towards(grip, grip, -1.0)  # close on the cube
    if np.linalg.norm(rel[:2]) > 0.01:
        return move_towards(grip, np.array([*cube[:2], cube[2] + _CLEARANCE]), 1.0)
    return move_towards(grip, cube, 1.0)  # descend with the fingers open


POLICIES = {"reach": reach_action, "push": push_action, "slide": slide_action, "pick_and_place": pick_and_place_action}
"""Scripted policy per task name."""


def policy_for(env_id: str):
    """The scripted policy that matches an env id (Reach, Push, Slide or PickAndPlace in its name)."""
    for key, name in (("PickAndPlace", "pick_and_place"), ("Push", "push"), ("Slide", "slide"), ("Reach", "reach")):
        if key in env_id:
            return POLICIES[name]
    raise ValueError(f"no scripted policy for env id {env_id!r}; ids must name Reach, Push, Slide or PickAndPlace")
