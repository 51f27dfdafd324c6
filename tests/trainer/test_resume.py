"""Checkpoints: a run stopped mid-epoch and resumed continues exactly where it stopped."""

import numpy as np
import pytest
import torch

from tests.trainer._small import small_config
from zarm_envs.trainer import checkpoint
from zarm_envs.trainer.errors import CheckpointError, ConfigError
from zarm_envs.trainer.loop import train
from zarm_envs.trainer.run_state import config_for_resume

KEYS = ("epoch", "env_steps", "updates", "episodes", "test_success", "train_success", "buffer_transitions", "beta")


@pytest.mark.parametrize("replay", ["her", "pher-rank", "pher-prop"])
def test_stop_and_resume_equals_an_uninterrupted_run(tmp_path, replay):
    base = {"algo": "td3", "replay": replay, "epochs": 2, "cycles_per_epoch": 4, "updates_per_cycle": 10,
            "n_test_episodes": 3}
    straight = train(small_config(tmp_path / "a", **base))

    stopped = train(small_config(tmp_path / "b", **base), stop_after_cycles=6)  # epoch 2, cycle 2
    assert stopped.interrupted and not stopped.stopped_by_user and len(stopped.history) == 1
    payload = checkpoint.load(stopped.run_dir)
    assert (payload["progress"]["epoch"], payload["progress"]["cycle"]) == (1, 2)
    assert payload["replay"]["episodes"]["n_episodes"] == 6  # the buffer is in the checkpoint
    cfg, payload = config_for_resume(stopped.run_dir)
    resumed = train(cfg, resume_payload=payload)

    assert not resumed.interrupted
    assert len(resumed.history) == len(straight.history) == 2
    for a, b in zip(straight.history, resumed.history):
        assert {k: a[k] for k in KEYS} == {k: b[k] for k in KEYS}
        assert a["losses/qf_loss"] == pytest.approx(b["losses/qf_loss"], rel=1e-6)
    final_a, final_b = checkpoint.load(straight.run_dir), checkpoint.load(resumed.run_dir)
    for name in ("obs", "ag", "g", "actions"):
        np.testing.assert_array_equal(final_a["replay"]["episodes"][name], final_b["replay"]["episodes"][name])
    if replay != "her":
        np.testing.assert_array_equal(final_a["replay"]["priorities"]["values"],
                                      final_b["replay"]["priorities"]["values"])
    for key, tensor in final_a["agent"]["modules"]["actor"].items():
        torch.testing.assert_close(tensor, final_b["agent"]["modules"]["actor"][key], rtol=0, atol=0)


def test_one_epoch_per_call_equals_an_uninterrupted_run_beta_included(tmp_path):
    """A driver that trains runs side by side one epoch at a time keeps the planned run's beta schedule."""
    base = {"algo": "ddpg", "replay": "pher-rank", "epochs": 3, "cycles_per_epoch": 2, "updates_per_cycle": 5,
            "n_test_episodes": 1}
    straight = train(small_config(tmp_path / "a", **base))
    sliced = train(small_config(tmp_path / "b", **base), stop_after_epochs=1)
    assert sliced.interrupted and not sliced.stopped_by_user and len(sliced.history) == 1
    while sliced.interrupted:
        cfg, payload = config_for_resume(sliced.run_dir)
        sliced = train(cfg, resume_payload=payload, stop_after_epochs=1)
    assert [row["beta"] for row in straight.history] == pytest.approx([0.6, 0.8, 1.0])
    for a, b in zip(straight.history, sliced.history, strict=True):
        assert {k: a[k] for k in KEYS} == {k: b[k] for k in KEYS}


def test_ctrl_c_saves_at_the_end_of_the_cycle_and_says_it_was_the_user(tmp_path, monkeypatch):
    """A driver looping over runs (benchmarks/trainer/curves.py) needs to tell Ctrl-C from its own limits."""
    import signal

    from zarm_envs.trainer import loop

    original, calls = loop.run_cycle, []

    def cycle_then_ctrl_c(run):
        original(run)
        calls.append(1)
        if len(calls) == 3:
            signal.raise_signal(signal.SIGINT)  # as a Ctrl-C during the third cycle

    monkeypatch.setattr(loop, "run_cycle", cycle_then_ctrl_c)
    result = train(small_config(tmp_path, epochs=2, cycles_per_epoch=2, updates_per_cycle=5, n_test_episodes=1))
    assert result.interrupted and result.stopped_by_user
    payload = checkpoint.load(result.run_dir)
    assert (payload["progress"]["epoch"], payload["progress"]["cycle"]) == (1, 1)  # epoch 2, first cycle done


def test_resume_can_extend_epochs_but_not_change_the_algorithm(tmp_path):
    first = train(small_config(tmp_path, epochs=1, cycles_per_epoch=2, updates_per_cycle=5, n_test_episodes=1))
    cfg, payload = config_for_resume(first.run_dir, {"epochs": 2})
    assert train(cfg, resume_payload=payload).history[-1]["epoch"] == 2
    with pytest.raises(ConfigError, match="--algo cannot change on resume"):
        config_for_resume(first.run_dir, {"algo": "sac"})


def test_a_copied_run_folder_resumes_into_the_copy(tmp_path):
    import shutil

    first = train(small_config(tmp_path / "original", epochs=1, cycles_per_epoch=2, updates_per_cycle=5,
                               n_test_episodes=1))
    copy = tmp_path / "copy"
    shutil.copytree(first.run_dir, copy)
    cfg, payload = config_for_resume(copy, {"epochs": 2})
    assert cfg.run_dir == str(copy)
    train(cfg, resume_payload=payload)
    assert checkpoint.load(copy)["progress"]["epoch"] == 2
    assert checkpoint.load(first.run_dir)["progress"]["epoch"] == 1  # the original is untouched
    elsewhere = tmp_path / "elsewhere"
    assert config_for_resume(copy, {"run_dir": str(elsewhere)})[0].run_dir == str(elsewhere)


def test_missing_checkpoint_is_a_clear_error(tmp_path):
    with pytest.raises(CheckpointError, match="no checkpoint at"):
        checkpoint.load(tmp_path / "nowhere")
    bad = tmp_path / "checkpoint.pt"
    bad.write_text("not a checkpoint")
    with pytest.raises(CheckpointError, match="cannot read checkpoint"):
        checkpoint.load(tmp_path)
