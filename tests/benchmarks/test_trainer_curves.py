"""The learning-curve driver (benchmarks.trainer.curves): Ctrl-C between epochs, --set parsing."""

import os
import signal
import sys
import types
from pathlib import Path

import pytest

from benchmarks.trainer import curves


def test_sigint_between_two_epochs_stops_the_driver_before_the_next_one(tmp_path, monkeypatch):
    """A SIGINT that lands outside train() (its own handler is off then) still stops the driver cleanly."""
    from zarm_envs.trainer import loop

    trained = []

    def fake_train(cfg, resume_payload=None, stop_after_epochs=None):
        run_dir = Path(cfg.run_dir)
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "progress.csv").write_text("epoch,test_success\n1,0.5\n")
        trained.append(cfg.seed)
        os.kill(os.getpid(), signal.SIGINT)  # arrives after this job's epoch, before the next job's
        return types.SimpleNamespace(stopped_by_user=False)

    monkeypatch.setattr(loop, "train", fake_train)
    monkeypatch.setattr(sys, "argv", ["curves.py", "--envs", "zarm_envs/FetchReach-v0", "--algos", "ddpg",
                                      "--replays", "her", "--seeds", "0", "1", "--epochs", "3",
                                      "--out", str(tmp_path)])
    previous = signal.getsignal(signal.SIGINT)
    try:
        curves.main()
    finally:
        signal.signal(signal.SIGINT, previous)
    assert trained == [0]
    assert (tmp_path / "curves.csv").read_text().count("\n") == 2  # header + seed 0's epoch 1


def test_set_overrides_parse_each_value_as_its_fields_type():
    out = curves.config_overrides(["polyak=0.99", "hidden=64,64", "tensorboard=false",
                                   "env_kwargs={'real_time': True}"])
    assert out == {"polyak": 0.99, "hidden": (64, 64), "tensorboard": False, "env_kwargs": {"real_time": True}}
    with pytest.raises(SystemExit, match="takes a dict literal"):
        curves.config_overrides(["env_kwargs=[1, 2]"])
    with pytest.raises(SystemExit, match="other than the job's own"):
        curves.config_overrides(["seed=3"])
