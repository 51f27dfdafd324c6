"""load_policy: a checkpoint's actor on its own acts exactly as the trained run does, and refuses bad input."""

import numpy as np
import pytest

from zarm_envs.trainer import ConfigError, checkpoint
from zarm_envs.trainer.agent_policy import collect_episode
from zarm_envs.trainer.evaluate import evaluate_checkpoint
from zarm_envs.trainer.goal_env import EVAL_STREAM, seed_for
from zarm_envs.trainer.loop import train
from zarm_envs.trainer.policy import load_policy
from zarm_envs.trainer.run_state import build_run, restore

from ._small import small_config


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    tmp_path = tmp_path_factory.mktemp("policy")
    cfg = small_config(tmp_path, algo="td3", replay="pher-rank", epochs=1, cycles_per_epoch=2, n_test_episodes=2,
                       hidden=(32, 32), buffer_size=2000)
    train(cfg)
    return cfg.run_dir


def test_loaded_policy_acts_as_the_restored_run_and_evaluation_matches_the_trainers_rollouts(trained):
    policy = load_policy(trained)
    assert policy.env_id == "zarm_envs/FetchReach-v0" and policy.epoch == 1 and "td3 pher-rank s0" in policy.label
    payload = checkpoint.load(trained)
    from zarm_envs.trainer.config import config_from_dict

    run = build_run(config_from_dict(dict(payload["config"], tensorboard=False, progress_bar=False)))
    restore(run, payload)
    obs, _ = run.test_env.reset(seed=3)
    expected = run.agent.act(run.inputs(obs["observation"][None], obs["desired_goal"][None]), False, run.rng)[0]
    action = policy(obs)
    assert action.dtype == np.float32 and action.shape == (4,)
    np.testing.assert_allclose(action, expected, rtol=0, atol=1e-6)
    batch = {k: np.stack([v, v]) for k, v in obs.items()}
    assert policy(batch).shape == (2, 4)
    np.testing.assert_allclose(policy(batch)[1], action, atol=1e-6)

    success, n = evaluate_checkpoint(trained, episodes=4, seed=7)
    by_trainer = [collect_episode(run, run.test_env, seed_for(7, EVAL_STREAM, i), explore=False)[1]
                  for i in range(4)]
    assert n == 4 and success == pytest.approx(np.mean(by_trainer))


@pytest.mark.parametrize(("obs", "message"), [
    ({"observation": np.zeros(10)}, r"'observation' and 'desired_goal', got \['observation'\]"),
    ({"observation": np.zeros(9), "desired_goal": np.zeros(3)}, r"observation must have shape \(10,\) or \(N, 10\), got \(9,\)"),
    ({"observation": np.zeros(10), "desired_goal": np.array([0.0, np.nan, 0.0])}, "desired_goal holds non-finite"),
    ({"observation": np.zeros((2, 10)), "desired_goal": np.zeros((3, 3))}, "differ in length"),
    (np.zeros(13), "got ndarray"),
])
def test_bad_observations_are_refused_with_the_bad_value_named(trained, obs, message):
    with pytest.raises(ConfigError, match=message):
        load_policy(trained)(obs)


def test_a_checkpoint_that_does_not_fit_its_env_is_refused(trained, tmp_path):
    payload = checkpoint.load(trained)
    payload["config"]["env"] = "zarm_envs/FetchPush-v0"  # 25-dim observations against the stored 10
    payload.pop("format_version", None)
    checkpoint.save(tmp_path / "checkpoint.pt", payload)
    with pytest.raises(ConfigError, match="does not fit env 'zarm_envs/FetchPush-v0'"):
        load_policy(tmp_path)


def test_evaluation_refuses_an_empty_gif_and_a_missing_cuda_device(trained, tmp_path):
    with pytest.raises(ConfigError, match="gif_episodes must be >= 1 to write a GIF, got 0"):
        evaluate_checkpoint(trained, episodes=1, gif=str(tmp_path / "x.gif"), gif_episodes=0)
    assert not (tmp_path / "x.gif").exists()
    import torch

    if not torch.cuda.is_available():
        with pytest.raises(ConfigError, match="device 'cuda' requested but torch sees no CUDA device"):
            load_policy(trained, device="cuda")
