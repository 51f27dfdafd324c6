"""Target networks: averaged once per cycle (baselines) or after every gradient step (Spinning Up, DRLib)."""

import pytest
import torch

from tests.trainer._small import small_config
from zarm_envs.trainer.agents.base import Agent
from zarm_envs.trainer.errors import ConfigError
from zarm_envs.trainer.loop import train


@pytest.mark.parametrize("target_update, calls_per_cycle", [("cycle", 1), ("update", 5)])
def test_targets_are_averaged_once_per_cycle_or_after_every_update(tmp_path, monkeypatch, target_update,
                                                                   calls_per_cycle):
    calls = []
    original = Agent.update_targets
    monkeypatch.setattr(Agent, "update_targets", lambda self: (calls.append(1), original(self)))
    cfg = small_config(tmp_path, algo="ddpg", replay="her", epochs=1, cycles_per_epoch=3, updates_per_cycle=5,
                       n_test_episodes=1, target_update=target_update)
    train(cfg)
    assert len(calls) == 3 * calls_per_cycle


@pytest.mark.parametrize("algo", ["ddpg", "td3", "sac"])
def test_polyak_average_is_the_documented_formula(tmp_path, algo):
    from zarm_envs.trainer.run_state import build_run

    run = build_run(small_config(tmp_path, algo=algo, polyak=0.9).validate())
    pairs = list(run.agent.target_pairs())
    assert pairs
    with torch.no_grad():
        for net, _ in pairs:
            for p in net.parameters():
                p.add_(torch.randn_like(p))  # make online and target differ
    before = [([p.clone() for p in net.parameters()], [t.clone() for t in target.parameters()])
              for net, target in pairs]
    run.agent.update_targets()
    for (net, target), (online, old) in zip(pairs, before):
        for t, p, t0 in zip(target.parameters(), online, old):
            torch.testing.assert_close(t, 0.9 * t0 + 0.1 * p)


def test_unknown_target_update_is_a_clear_error(tmp_path):
    with pytest.raises(ConfigError, match="unknown target_update 'step'; choose one of cycle, update"):
        small_config(tmp_path, target_update="step").validate()
