"""How forgiving is each PickAndPlace env's grasp? Close the gripper off the cube's centre, lift, count what holds.

    python -m benchmarks.twin.grasp_basin [--envs ID ...] [--seeds 20] [--offsets-cm -2 -1 0 1 2] \\
        [--lift-speeds 0.4 0.66 1]

A learning policy rarely closes the fingers exactly around the cube's centre. If one env held the cube only when
the grip point is within a few millimetres of it, lifting would be rarer in its replay buffer and PickAndPlace
slower to learn there. For each reset seed and each offset (dx, dy, dz) of the grip point from the cube's
centre, a scripted sequence (`zarm_envs.scripted_grasp.grasp_trial`) opens the gripper above the offset point,
comes down to it, closes for 5 steps, lifts 8 cm at the given speed (|action| per axis; 1 = 5 cm per step) and
waits 5 steps. The cube counts as held if it is then more than 5 cm above its rest height and within 3 cm of the
grip point. The script also reports how often the open fingers moved the cube by more than 5 mm on the way down
(they touched it), how many of the lost cubes tilted by more than 30 degrees at some step after the fingers
closed (they pivoted out between the pads rather than slid straight down), and what share of 200 episodes of
uniform random actions raise the cube by more than 2 cm (the lifting data that exploration alone gives the
buffer), and how hard the grip point accelerates under those actions (per 2 ms physics substep; the cube must be
carried through these accelerations).
"""

from __future__ import annotations

import argparse
import itertools

import gymnasium as gym
import mujoco
import numpy as np

import zarm_envs  # noqa: F401
from zarm_envs.scripted_grasp import grasp_trial

RANDOM_LIFT = 0.02
"""An episode of random actions lifts the cube if it rises more than this above its rest height [m]."""


def random_lift_share(env: gym.Env, episodes: int) -> float:
    """Share of episodes of uniform random actions (seeded) in which the cube rises by more than 2 cm."""
    rng = np.random.default_rng(0)
    lifted = 0
    for seed in range(episodes):
        obs, _ = env.reset(seed=seed)
        rest_z, top = obs["observation"][5], -np.inf
        for _ in range(env.spec.max_episode_steps or 50):
            obs, *_ = env.step(rng.uniform(-1.0, 1.0, 4).astype(np.float32))
            top = max(top, obs["observation"][5])
        lifted += top > rest_z + RANDOM_LIFT
    return lifted / episodes


def tcp_acceleration(env: gym.Env, episodes: int = 20) -> tuple[float, float]:
    """Median and 99th percentile [m/s^2] of the grip point's acceleration, per physics substep, over seeded
    episodes of uniform random actions (finite differences of its position, read by a MuJoCo control callback)."""
    model = env.unwrapped.model
    site = model.sensor_objid[model.sensor(env.unwrapped.robot.sensors.grip_pos).id]
    positions: list[np.ndarray] = []
    accelerations: list[np.ndarray] = []
    rng = np.random.default_rng(1)
    mujoco.set_mjcb_control(lambda m, d: positions.append(d.site_xpos[site].copy()))
    try:
        for seed in range(episodes):
            env.reset(seed=seed)
            positions.clear()
            for _ in range(env.spec.max_episode_steps or 50):
                env.step(rng.uniform(-1.0, 1.0, 4).astype(np.float32))
            path = np.array(positions)
            accelerations.append(np.linalg.norm(np.diff(path, 2, axis=0), axis=1) / model.opt.timestep**2)
    finally:
        mujoco.set_mjcb_control(None)
    values = np.concatenate(accelerations)
    return float(np.median(values)), float(np.percentile(values, 99))


def basin(env_id: str, seeds: int, offsets_cm: list[float], lift_speeds: list[float]) -> dict:
    """Held and touched shares per (lift speed, dx, dy, dz) offset, over ``seeds`` reset seeds."""
    env = gym.make(env_id)
    table = {}
    for speed, dx, dy, dz in itertools.product(lift_speeds, offsets_cm, offsets_cm, (-1.0, 0.0, 1.0)):
        offset = np.array([dx, dy, dz]) * 1e-2
        results = np.array([grasp_trial(env, seed, offset, speed) for seed in range(seeds)])
        table[speed, dx, dy, dz] = results.mean(axis=0)
    return {"table": table, "random_lift": random_lift_share(env, 200), "acceleration": tcp_acceleration(env)}


def print_report(env_id: str, result: dict, offsets_cm: list[float], lift_speeds: list[float]) -> None:
    """One held-share grid (dx rows, dy columns, mean over dz) per lift speed, and the summary shares."""
    table = result["table"]
    print(f"\n## {env_id}")
    print(f"uniform random actions raise the cube > 2 cm in {result['random_lift']:.3f} of 200 episodes")
    median, p99 = result["acceleration"]
    print(f"grip point acceleration per 2 ms substep under uniform random actions: median {median:.0f}, "
          f"p99 {p99:.0f} m/s^2")
    for speed in lift_speeds:
        rows = {k: v for k, v in table.items() if k[0] == speed}
        held = np.mean([v[0] for v in rows.values()])
        touched = np.mean([v[1] for v in rows.values()])
        lost = 1.0 - held
        tilted = np.mean([v[2] for v in rows.values()]) / lost if lost > 0 else float("nan")
        centre = np.mean([v[0] for k, v in rows.items() if k[1] == 0 and k[2] == 0])
        print(f"\nlift speed {speed}: held {held:.3f} of all offsets (centre column dx = dy = 0: {centre:.3f}); "
              f"cube touched on the way down {touched:.3f}; lost cubes that tilted > 30 deg after the close: {tilted:.2f}")
        print("held share, mean over dz in {-1, 0, 1} cm; rows dx [cm], columns dy [cm]")
        print("| dx \\ dy | " + " | ".join(f"{dy:+g}" for dy in offsets_cm) + " |")
        print("|---" * (len(offsets_cm) + 1) + "|")
        for dx in offsets_cm:
            cells = [np.mean([rows[speed, dx, dy, dz][0] for dz in (-1.0, 0.0, 1.0)]) for dy in offsets_cm]
            print(f"| {dx:+g} | " + " | ".join(f"{c:.2f}" for c in cells) + " |")
        for dz in (-1.0, 0.0, 1.0):
            print(f"  dz {dz:+g} cm: held {np.mean([v[0] for k, v in rows.items() if k[3] == dz]):.3f}")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", nargs="+", default=["zarm_envs/FetchPickAndPlace-v0", "ZArmPickAndPlace-v0"])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--offsets-cm", type=float, nargs="+", default=[-2.0, -1.0, 0.0, 1.0, 2.0])
    parser.add_argument("--lift-speeds", type=float, nargs="+", default=[0.4, 0.66, 1.0])
    args = parser.parse_args(argv)
    for env_id in args.envs:
        print_report(env_id, basin(env_id, args.seeds, args.offsets_cm, args.lift_speeds), args.offsets_cm,
                     args.lift_speeds)


if __name__ == "__main__":
    main()
