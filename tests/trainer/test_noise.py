"""Coloured exploration noise: unit variance per step, spectrum 1/f^beta, white noise unchanged, bad values named."""

import numpy as np
import pytest

from tests.trainer._small import small_config
from zarm_envs.trainer.agent_policy import collect_episode
from zarm_envs.trainer.agents import make_agent
from zarm_envs.trainer.config import TrainConfig
from zarm_envs.trainer.errors import ConfigError
from zarm_envs.trainer.noise import colored_gaussian
from zarm_envs.trainer.run_state import build_run


@pytest.mark.parametrize("n_steps", [50, 51])
@pytest.mark.parametrize("beta", [0.0, 1.0, 2.0])
def test_every_step_has_zero_mean_and_unit_variance(beta, n_steps):
    x = colored_gaussian(beta, n_steps, 40_000, np.random.default_rng(0))
    assert x.shape == (n_steps, 40_000)
    np.testing.assert_allclose(x.mean(axis=1), 0.0, atol=0.03)
    np.testing.assert_allclose(x.var(axis=1), 1.0, atol=0.04)  # 40k draws: sampling error about 0.007


@pytest.mark.parametrize("beta", [0.0, 1.0, 2.0])
def test_the_power_spectrum_falls_as_one_over_f_to_the_beta(beta):
    x = colored_gaussian(beta, 64, 20_000, np.random.default_rng(1))
    power = (np.abs(np.fft.rfft(x, axis=0)) ** 2).mean(axis=1)
    freqs = np.fft.rfftfreq(64)
    k = slice(1, 32)  # all bins but DC and Nyquist
    slope = np.polyfit(np.log(freqs[k]), np.log(power[k]), 1)[0]
    assert abs(slope + beta) < 0.05, slope


def test_colour_correlates_neighbouring_steps_and_white_noise_does_not():
    lag1 = {}
    for beta in (0.0, 1.0, 2.0):
        x = colored_gaussian(beta, 50, 20_000, np.random.default_rng(2))
        lag1[beta] = float(np.mean(x[:-1] * x[1:]))
    assert abs(lag1[0.0]) < 0.02
    assert 0.5 < lag1[1.0] < lag1[2.0] < 1.0, lag1


def test_a_step_of_noise_replaces_the_white_draw():
    agent = make_agent(5, 2, 1.0, TrainConfig(algo="td3", random_eps=0.0, noise_eps=0.5))
    x = np.zeros((1, 5))
    deterministic = agent.act(x, False, np.random.default_rng(0))
    given = np.array([[0.4, -0.2]])
    np.testing.assert_allclose(agent.act(x, True, np.random.default_rng(0), given),
                               np.clip(deterministic + 0.5 * given, -1, 1))


def test_red_noise_changes_the_episode_and_smooths_its_actions(tmp_path):
    """Same seeds and untrained policy; only noise_beta differs."""
    white = build_run(small_config(tmp_path))
    red = build_run(small_config(tmp_path, noise_beta=2.0))
    a, _ = collect_episode(white, white.env, seed=3, explore=True)
    b, _ = collect_episode(red, red.env, seed=3, explore=True)
    steps = np.diff(a["actions"], axis=0), np.diff(b["actions"], axis=0)
    assert not np.allclose(a["actions"], b["actions"])
    # the red episode's actions change less from step to step (same policy, same noise size)
    assert np.abs(steps[1]).mean() < 0.7 * np.abs(steps[0]).mean()


@pytest.mark.parametrize("values, field", [({"noise_beta": -1.0}, "noise_beta"),
                                           ({"noise_beta": float("nan")}, "noise_beta"),
                                           ({"noise_beta": 1.0, "algo": "sac"}, "noise_beta")])
def test_bad_noise_settings_are_refused_by_name(values, field):
    with pytest.raises(ConfigError, match=field):
        TrainConfig(**values).validate()
