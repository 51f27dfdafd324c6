"""Each algorithm, with uniform HER and with rank-based PHER, learns FetchReach to >= 0.9 test success.

Budget: at most 6 epochs of 500 env steps and 400 updates (2 x 256 nets, batch 128), stopping once two
consecutive epochs reach 0.9 on 20 deterministic test episodes. Seeded; measured to solve by epoch 3-4.
"""

import pytest

from tests.trainer._small import small_config
from zarm_envs.trainer.loop import train


@pytest.mark.parametrize("replay", ["her", "pher-rank"])
@pytest.mark.parametrize("algo", ["ddpg", "td3", "sac"])
def test_learns_reach(tmp_path, algo, replay):
    cfg = small_config(tmp_path, algo=algo, replay=replay, epochs=6, stop_success=0.9, stop_patience=2)
    history = train(cfg).history
    successes = [row["test_success"] for row in history]
    assert successes[-1] >= 0.9, successes
    assert history[-1]["env_steps"] == len(history) * 500
    assert history[-1]["updates"] == len(history) * 400


def test_proportional_pher_runs_and_learns(tmp_path):
    cfg = small_config(tmp_path, algo="ddpg", replay="pher-prop", epochs=6, stop_success=0.9, stop_patience=2)
    successes = [row["test_success"] for row in train(cfg).history]
    assert successes[-1] >= 0.9, successes


@pytest.mark.parametrize("algo", ["td3", "sac"])
def test_bf16_updates_learn_reach(tmp_path, algo):
    """precision="bf16" (bfloat16 hidden-layer products) learns within the same budget as fp32."""
    cfg = small_config(tmp_path, algo=algo, replay="pher-rank", precision="bf16", epochs=6, stop_success=0.9,
                       stop_patience=2)
    successes = [row["test_success"] for row in train(cfg).history]
    assert successes[-1] >= 0.9, successes


@pytest.mark.parametrize("algo", ["ddpg", "td3"])
def test_glorot_init_learns_reach(tmp_path, algo):
    """init="glorot" (baselines' Glorot-uniform weights, zero biases) learns within the same budget.

    Measured: DDPG holds 0.9 from epoch 3 and TD3 from epoch 3 (torch init: 4 and 3). SAC with glorot
    reaches 1.0 only at epoch 6, the budget's last, so it is not tested here: too close to the edge.
    """
    cfg = small_config(tmp_path, algo=algo, replay="pher-rank", init="glorot", epochs=6, stop_success=0.9,
                       stop_patience=2)
    successes = [row["test_success"] for row in train(cfg).history]
    assert successes[-1] >= 0.9, successes
