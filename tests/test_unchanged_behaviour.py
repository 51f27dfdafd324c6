"""Behaviour recorded before the restructure (issue 6) must not change: every env id's seeded rollout,
and the first epoch of a short seeded training run.

The values in `tests/data/` were recorded on commit 3cfc424 (before any restructure) with
`python -m tests.test_unchanged_behaviour --record`. Re-record only when a change of behaviour is intended,
and say so in the commit message.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

DATA = Path(__file__).resolve().parent / "data"
ROLLOUTS = DATA / "recorded_rollouts.npz"
FIRST_EPOCH = DATA / "recorded_first_epoch.json"
RECORDED_IDS = [
    f"{prefix}{task}{reward}-v0"
    for prefix in ("zarm_envs/Fetch", "ZArm")
    for task in ("Reach", "Push", "PickAndPlace")
    for reward in ("", "Dense")
]
"""The ids that existed when the values were recorded (ids added later have their own tests)."""
N_STEPS = 50
EPOCH_KEYS = ("env_steps", "updates", "episodes", "train_success", "test_success")
"""Counters and success rates of the first epoch; losses are compared to a relative 1e-6."""


def rollout(env_id: str, seed: int = 3) -> dict[str, np.ndarray]:
    """One seeded episode of seeded uniform actions: observations, goals, rewards, successes."""
    import zarm_envs  # noqa: F401  (registers the ids)

    env = gym.make(env_id)
    obs, _ = env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, size=(N_STEPS, 4)).astype(np.float32)
    rows: dict[str, list] = {"observation": [obs["observation"]], "achieved_goal": [obs["achieved_goal"]],
                             "desired_goal": [obs["desired_goal"]], "reward": [], "is_success": []}
    for action in actions:
        obs, reward, _, _, info = env.step(action)
        for key in ("observation", "achieved_goal", "desired_goal"):
            rows[key].append(obs[key])
        rows["reward"].append(reward)
        rows["is_success"].append(info["is_success"])
    env.close()
    return {key: np.asarray(value, dtype=np.float64) for key, value in rows.items()}


def first_epoch(tmp_dir: Path) -> dict[str, float]:
    """The first epoch's progress row of a small seeded TD3 + rank-PHER run on FetchReach."""
    from zarm_envs.trainer import TrainConfig
    from zarm_envs.trainer.loop import train

    cfg = TrainConfig(env="zarm_envs/FetchReach-v0", algo="td3", replay="pher-rank", seed=0, epochs=1,
                      cycles_per_epoch=4, updates_per_cycle=20, batch_size=64, hidden=(64, 64), buffer_size=5_000,
                      n_test_episodes=5, run_dir=str(tmp_dir / "run"), tensorboard=False, progress_bar=False,
                      torch_threads=1)
    row = train(cfg).history[0]
    timing = {"wall_s", "epoch_s", "SPS", "rollout_s", "update_s", "eval_s", "updates_per_s"}
    return {key: float(value) for key, value in row.items() if key not in timing}


@pytest.mark.parametrize("env_id", RECORDED_IDS)
def test_rollout_is_unchanged(env_id):
    recorded = np.load(ROLLOUTS)
    now = rollout(env_id)
    for key, value in now.items():
        np.testing.assert_allclose(value, recorded[f"{env_id}|{key}"], rtol=1e-9, atol=1e-9, err_msg=key)


def test_first_training_epoch_is_unchanged(tmp_path):
    recorded = json.loads(FIRST_EPOCH.read_text())
    now = first_epoch(tmp_path)
    for key in EPOCH_KEYS:
        assert now[key] == recorded[key], key
    for key, value in recorded.items():
        if key.startswith("losses/"):
            assert now[key] == pytest.approx(value, rel=1e-6), key


def _record() -> None:
    import tempfile

    DATA.mkdir(exist_ok=True)
    arrays = {f"{env_id}|{key}": value for env_id in RECORDED_IDS for key, value in rollout(env_id).items()}
    np.savez_compressed(ROLLOUTS, **arrays)
    with tempfile.TemporaryDirectory() as tmp:
        FIRST_EPOCH.write_text(json.dumps(first_epoch(Path(tmp)), indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--record", action="store_true", help="overwrite the recorded values")
    if parser.parse_args().record:
        _record()
