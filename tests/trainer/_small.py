"""A small, fast configuration on FetchReach shared by the trainer tests."""

from zarm_envs.trainer import TrainConfig

REACH = "zarm_envs/FetchReach-v0"


def small_config(tmp_path, **overrides) -> TrainConfig:
    """10 cycles x 40 updates per epoch (500 env steps), 2 x 256 nets, batch 128, quiet."""
    values = {"env": REACH, "seed": 0, "epochs": 2, "cycles_per_epoch": 10, "updates_per_cycle": 40,
              "batch_size": 128, "hidden": (256, 256), "buffer_size": 20_000, "n_test_episodes": 20,
              "run_dir": str(tmp_path / "run"), "tensorboard": False, "progress_bar": False, "torch_threads": 1}
    values.update(overrides)
    return TrainConfig(**values)
