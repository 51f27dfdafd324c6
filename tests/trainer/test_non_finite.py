"""NaN from the env or from a diverged critic stops training with an error that says where, and loses nothing."""

import gymnasium as gym
import numpy as np
import pytest

from tests.trainer._small import REACH, small_config
from zarm_envs.trainer.agents.ddpg import DDPG
from zarm_envs.trainer.errors import TrainerError
from zarm_envs.trainer.loop import train


class NanObservationAtStep(gym.Wrapper):
    """FetchReach whose observation turns NaN at one step of every episode (a physics blow-up stand-in)."""

    def __init__(self, step: int = 3) -> None:
        super().__init__(gym.make(REACH))
        self.bad_step, self.t = step, 0

    def reset(self, **kwargs):
        self.t = 0
        return self.env.reset(**kwargs)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.t += 1
        if self.t == self.bad_step:
            obs = {**obs, "observation": np.full_like(obs["observation"], np.nan)}
        return obs, reward, terminated, truncated, info


gym.register("NanObservationAtStep3-v0", entry_point=NanObservationAtStep, max_episode_steps=50)


def test_a_non_finite_observation_names_the_key_step_and_reset_seed(tmp_path):
    cfg = small_config(tmp_path, env="NanObservationAtStep3-v0", algo="ddpg", epochs=1)
    with pytest.raises(TrainerError, match=r"non-finite observation at step 3 of the episode reset with seed \d+"):
        train(cfg)


def test_a_diverged_critic_stops_with_a_clear_error_and_keeps_the_last_checkpoint(tmp_path, monkeypatch):
    cfg = small_config(tmp_path, algo="ddpg", epochs=2)
    train(cfg, stop_after_epochs=1)
    checkpoint = tmp_path / "run" / "checkpoint.pt"
    saved = checkpoint.read_bytes()
    real_update = DDPG.update

    def diverging_update(self, *args, **kwargs):
        td_abs, metrics = real_update(self, *args, **kwargs)
        return td_abs * np.nan, metrics

    monkeypatch.setattr(DDPG, "update", diverging_update)
    from zarm_envs.trainer.run_state import config_for_resume

    cfg, payload = config_for_resume(tmp_path / "run", {"epochs": 2})
    with pytest.raises(TrainerError, match=r"critic diverged: non-finite TD error at update 401 \(epoch 2, cycle 1\)"):
        train(cfg, resume_payload=payload)
    assert checkpoint.read_bytes() == saved


class UnstableAtStep(NanObservationAtStep):
    """FetchReach whose physics 'blows up' at one step: the env raises, as the zarm envs do on a MuJoCo warning."""

    def step(self, action):
        if self.t + 1 == self.bad_step:
            from zarm_envs.errors import SimulationUnstableError

            raise SimulationUnstableError("MuJoCo warning: bad accelerations (a test stand-in)")
        return super().step(action)


gym.register("UnstableAtStep3-v0", entry_point=UnstableAtStep, max_episode_steps=50)


def test_zarm_train_reports_an_env_error_as_an_error_not_a_traceback(tmp_path, capsys):
    from zarm_envs.trainer.cli import train_main

    status = train_main(["--env", "UnstableAtStep3-v0", "--epochs", "1", "--cycles-per-epoch", "1",
                         "--hidden", "16", "--buffer-size", "1000", "--no-progress-bar", "--no-tensorboard",
                         "--run-dir", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 2
    assert "the env failed: SimulationUnstableError: MuJoCo warning: bad accelerations" in err
    assert not (tmp_path / "checkpoint.pt").exists()
