"""The trainer runs on the Z-Arm twin's object tasks (the issue's paper-style command), not only on Reach."""

import math

import pytest

from tests.trainer._small import small_config
from zarm_envs import MAX_EPISODE_STEPS
from zarm_envs.trainer.loop import train


@pytest.mark.parametrize("env_id", ["ZArmPush-v0", "ZArmPickAndPlace-v0"])
def test_one_small_pher_td3_epoch_on_the_twin(tmp_path, env_id):
    cfg = small_config(tmp_path, env=env_id, algo="td3", replay="pher-rank", epochs=1, cycles_per_epoch=2,
                       updates_per_cycle=5, batch_size=32, hidden=(32, 32), n_test_episodes=1)
    result = train(cfg)
    (row,) = result.history
    assert (row["episodes"], row["env_steps"], row["updates"]) == (2, 2 * MAX_EPISODE_STEPS, 10)
    assert row["buffer_transitions"] == row["env_steps"]
    assert 0.0 <= row["test_success"] <= 1.0
    assert all(math.isfinite(row[key]) for key in row if key.startswith("losses/"))
    assert (result.run_dir / "checkpoint.pt").is_file()
