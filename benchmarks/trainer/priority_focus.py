"""Where does prioritized replay put its sampling mass? A diagnostic read from training checkpoints.

For each checkpoint (a zarm-train run folder or checkpoint.pt) it marks the stored transitions in which the
object moved (achieved goal displaced by more than --move-mm between t and t+1; for Push and PickAndPlace the
achieved goal is the object position) and reports:

- their share of the buffer, and the share of the sampling probability that falls on them,
- the same for whole episodes in which the object moved by more than --episode-cm, and for episodes in which
  it rose more than 2 cm above its start height at some step (lifted, or tipped up; PickAndPlace's goals in
  the air need such data), with the share of such episodes among the newest 10 %,
- the sampling mass on the newest 10 % of transitions (fresh data enters with the maximum priority),
- the mean priority (|TD error| + eps) of moving and still transitions.

Uniform HER puts exactly the buffer share on each group, so "focus" = mass share / buffer share is 1.0 for
it; a prioritization that learns where the information is should put more than 1.0 on the transitions that
move the object, since only they can teach the critic how to reach an object goal.

With --test-episodes N it also runs the checkpoint's policy for N deterministic test episodes (test-stream
reset seeds from index 10,000 on, which no training-time evaluation uses) and reports the share in which the
object moved by more than --episode-cm, the success rate, and the share of goals already met at reset
(distance < 5 cm), which tells a policy that pushes from one that only inherits easy resets. It also reports
the share in which the object rose by more than 2 cm at some step, and the success rate split by goal height:
goals less than 5 cm above the object's start (a push along the table can meet them, the success threshold
being 5 cm) and goals 5 cm or more above it (only a lift meets them; PickAndPlace only).

    python -m benchmarks.trainer.priority_focus \\
        /tmp/curves_fixbeta/push_ddpg/zarm_envs_FetchPush_v0_ddpg_pher-rank_s0 \\
        /tmp/curves_s1/push/zarm_envs_FetchPush_v0_ddpg_her_s1 --test-episodes 50
"""

from __future__ import annotations

import argparse

import numpy as np

from zarm_envs.trainer import checkpoint
from zarm_envs.trainer.readouts import RAISE_CM, carrying

FULL_SPEED = 0.9  # a step whose largest |action| component (x, y, z) is at least this moves at full speed


def sampling_probability(payload: dict, n_transitions: int) -> tuple[np.ndarray, np.ndarray | None]:
    """P(i) of every filled transition index 0..n-1 under the run's prioritizer, and the priorities (or None)."""
    cfg, state = payload["config"], payload["replay"]["priorities"]
    if cfg["replay"] == "her":
        return np.full(n_transitions, 1.0 / n_transitions), None
    alpha = 0.6 if cfg["alpha"] < 0 else cfg["alpha"]
    priority = np.zeros(n_transitions)
    priority[state["indices"]] = state["values"]
    if cfg["replay"] == "pher-prop":
        mass = priority ** alpha
    else:  # rank-based: P(rank r) proportional to r^-alpha, rank 1 = largest priority
        order = np.argsort(-priority, kind="stable")
        mass = np.empty(n_transitions)
        mass[order] = np.arange(1, n_transitions + 1, dtype=np.float64) ** -alpha
    return mass / mass.sum(), priority


def focus_report(payload: dict, move_mm: float, episode_cm: float) -> dict:
    """The figures of one loaded checkpoint (see the module docstring)."""
    replay = payload["replay"]["episodes"]
    ag = np.asarray(replay["ag"], dtype=np.float64)  # (E, T + 1, goal_dim)
    n_ep, horizon = ag.shape[0], ag.shape[1] - 1
    n = n_ep * horizon
    prob, priority = sampling_probability(payload, n)
    step_move = np.linalg.norm(ag[:, 1:] - ag[:, :-1], axis=-1).reshape(-1)  # flat index e * T + t
    moving = step_move > move_mm * 1e-3
    episode_move = np.linalg.norm(ag[:, -1] - ag[:, 0], axis=-1)
    moving_ep = np.repeat(episode_move > episode_cm * 1e-2, horizon)
    raising = ag[:, :, 2].max(axis=1) - ag[:, 0, 2] > RAISE_CM * 1e-2  # per episode: the object rose (lifted)
    # Newest 10 %: the ring writes slots in order, so next_slot is the oldest (slot 0 until it is full).
    age = (np.arange(n_ep) - int(replay["next_slot"])) % n_ep
    newest = np.repeat(age >= 0.9 * n_ep, horizon)
    cfg, progress = payload["config"], payload["progress"]
    row = {"run": f"{cfg['env']} {cfg['algo']} {cfg['replay']} s{cfg['seed']}", "epoch": progress["epoch"],
           "transitions": n}
    groups = (("moving step", moving), ("moving episode", moving_ep), ("raising episode", np.repeat(raising, horizon)),
              ("newest 10%", newest))
    for name, mask in groups:
        share, mass = mask.mean(), prob[mask].sum()
        row[name] = (share, mass, mass / share if share > 0 else float("nan"))
    row["raising share, newest 10% of episodes"] = raising[age >= 0.9 * n_ep].mean()
    if priority is not None:
        row["mean priority moving / still"] = (priority[moving].mean(), priority[~moving].mean())
    return row


def test_behaviour(payload: dict, n_episodes: int, episode_cm: float, test_env: str | None = None) -> dict:
    """Object-moved share, success and met-at-reset share over ``n_episodes`` deterministic test episodes.

    With ``test_env`` the checkpoint's policy acts in that env (the same spaces) instead of its own.
    """
    import os

    os.environ.setdefault("MUJOCO_GL", "egl")
    import torch

    from zarm_envs.trainer.config import config_from_dict
    from zarm_envs.trainer.agent_policy import collect_episode
    from zarm_envs.trainer.goal_env import TEST_STREAM, seed_for
    from zarm_envs.trainer.run_state import build_run, restore

    torch.set_num_threads(1)
    cfg = config_from_dict({**payload["config"], "tensorboard": False, "progress_bar": False})
    run = build_run(cfg)
    restore(run, payload)
    if test_env is not None:
        from zarm_envs.trainer.goal_env import make_env

        run.test_env = make_env(test_env, **cfg.env_kwargs)
    moved, success, met, raised, high_goal, carried, lost, held_actions = [], [], [], [], [], [], [], []
    for i in range(n_episodes):
        episode, ok = collect_episode(run, run.test_env, seed_for(cfg.seed, TEST_STREAM, 10_000 + i), explore=False)
        ag, goal = episode["ag"], episode["g"][0]
        moved.append(np.linalg.norm(ag[-1] - ag[0]) > episode_cm * 1e-2)
        met.append(np.linalg.norm(ag[0] - goal) < 0.05)
        raised.append(ag[:, 2].max() - ag[0, 2] > RAISE_CM * 1e-2)
        high_goal.append(goal[2] - ag[0, 2] >= 0.05)  # out of reach of a push: the cube must be lifted
        success.append(ok)
        was_held, was_lost, actions = carrying(episode)
        carried.append(was_held)
        if was_held:
            lost.append(was_lost)
        held_actions.append(actions)
    success, high_goal = np.array(success), np.array(high_goal)
    held_actions = np.concatenate(held_actions)
    return {"moved": float(np.mean(moved)), "success": float(np.mean(success)), "met": float(np.mean(met)),
            "raised": float(np.mean(raised)), "high goals": int(high_goal.sum()),
            "success, low goal": float(success[~high_goal].mean()) if (~high_goal).any() else float("nan"),
            "success, high goal": float(success[high_goal].mean()) if high_goal.any() else float("nan"),
            "carried": float(np.mean(carried)), "lost after carrying": float(np.mean(lost)) if lost else float("nan"),
            "full speed while held": float((np.abs(held_actions[:, :3]).max(axis=1) >= FULL_SPEED).mean())
            if len(held_actions) else float("nan"), "held steps": len(held_actions)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="run folders or checkpoint files")
    parser.add_argument("--move-mm", type=float, default=1.0, help="object displacement per step that counts as moving")
    parser.add_argument("--episode-cm", type=float, default=1.0, help="object displacement per episode that counts")
    parser.add_argument("--test-episodes", type=int, default=0, help="also run this many test episodes per run")
    parser.add_argument("--test-env", default=None, metavar="ID",
                        help="run the test episodes in this env (same spaces) instead of each run's own")
    args = parser.parse_args()
    print("| run | epoch | transitions | group | buffer share | sampling mass | focus |")
    print("|---|---|---|---|---|---|---|")
    payloads = [checkpoint.load(path) for path in args.runs]
    for payload in payloads:
        row = focus_report(payload, args.move_mm, args.episode_cm)
        for group in ("moving step", "moving episode", "raising episode", "newest 10%"):
            share, mass, focus = row[group]
            print(f"| {row['run']} | {row['epoch']} | {row['transitions']} | {group} | {share:.3f} | {mass:.3f} | "
                  f"{focus:.2f}x |")
        print(f"| {row['run']} | {row['epoch']} | | raising share of the newest 10% of episodes | "
              f"{row['raising share, newest 10% of episodes']:.3f} | | |")
        if "mean priority moving / still" in row:
            moving, still = row["mean priority moving / still"]
            print(f"| {row['run']} | {row['epoch']} | | mean priority moving / still | {moving:.3f} / {still:.3f} | "
                  f"| {moving / still:.2f}x |")
    if args.test_episodes:
        where = f" in {args.test_env}" if args.test_env else ""
        print(f"\n{args.test_episodes} deterministic test episodes per run{where} (reset seeds from test index "
              "10,000); carried: held aloft (> 2 cm up, within 3 cm of the grip) at some step; lost: of those, "
              "the share that left the gripper later; full speed: held steps whose largest |action| is >= 0.9:\n")
        print(f"| run | epoch | object moved > {args.episode_cm:g} cm | object raised > 2 cm | success | "
              "goal met at reset | success, goal < 5 cm above the object | success, goal >= 5 cm above (n) | "
              "carried | lost after carrying | full speed while held (held steps) |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for payload in payloads:
            cfg = payload["config"]
            b = test_behaviour(payload, args.test_episodes, args.episode_cm, args.test_env)
            print(f"| {cfg['env']} {cfg['algo']} {cfg['replay']} s{cfg['seed']} | {payload['progress']['epoch']} | "
                  f"{b['moved']:.2f} | {b['raised']:.2f} | {b['success']:.2f} | {b['met']:.2f} | "
                  f"{b['success, low goal']:.2f} | {b['success, high goal']:.2f} ({b['high goals']}) | "
                  f"{b['carried']:.2f} | {b['lost after carrying']:.2f} | {b['full speed while held']:.2f} "
                  f"({b['held steps']}) |")


if __name__ == "__main__":
    main()
