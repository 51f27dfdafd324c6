"""The trainer's pieces: the replay is one object, the policy loads without the training code, and a
checkpoint of the old format is refused with a clear error."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.trainer.test_replay import T, episode, sparse_reward
from zarm_envs.trainer import checkpoint
from zarm_envs.trainer.episode_buffer import EpisodeBuffer
from zarm_envs.trainer.errors import CheckpointError, ReplayError
from zarm_envs.trainer.hindsight import HindsightRelabeller
from zarm_envs.trainer.prioritized import make_prioritizer
from zarm_envs.trainer.replay import HindsightReplay

ROOT = Path(__file__).resolve().parents[2]


def make_replay(kind: str = "pher-rank") -> HindsightReplay:
    episodes = EpisodeBuffer(4 * T, T, obs_dim=4, goal_dim=3, action_dim=2)
    return HindsightReplay(episodes, HindsightRelabeller(episodes, sparse_reward, "future", k=4),
                           make_prioritizer(kind, episodes.capacity, 0.6, 1e-6, 40))


@pytest.mark.parametrize("kind", ["her", "pher-rank", "pher-prop"])
def test_a_sample_draws_priorities_then_relabels_as_the_parts_do_and_survives_a_round_trip(kind):
    replay, parts = make_replay(kind), make_replay(kind)
    for e in range(3):
        replay.add_episode(**episode(e), rng=np.random.default_rng(e))
        new = parts.episodes.store_episode(**episode(e))
        parts.prioritizer.add(new)
    replay.update_priorities(np.arange(5), np.linspace(0.1, 3.0, 5))
    parts.prioritizer.update(np.arange(5), np.linspace(0.1, 3.0, 5))
    replay.beta = parts.prioritizer.beta = 0.7
    batch = replay.sample(16, np.random.default_rng(9))
    rng = np.random.default_rng(9)
    indices, weights = parts.prioritizer.sample(16, rng)
    by_hand = parts.relabeller.batch(indices, rng)
    np.testing.assert_array_equal(batch.indices, indices)
    np.testing.assert_array_equal(batch.weight, weights)
    np.testing.assert_array_equal(batch.goal, by_hand.goal)
    clone = make_replay(kind)
    clone.load_state_dict(replay.state_dict())
    assert clone.beta == 0.7 and clone.n_transitions == 3 * T
    again = clone.sample(16, np.random.default_rng(9))
    np.testing.assert_array_equal(again.indices, indices)


def test_the_parts_must_share_the_replays_buffer():
    other = make_replay()
    with pytest.raises(ReplayError, match="own episode buffer"):
        HindsightReplay(EpisodeBuffer(4 * T, T, 4, 3, 2), other.relabeller, other.prioritizer)


def test_the_deployable_policy_imports_no_training_code():
    code = ("import sys, zarm_envs.trainer.policy; "
            "print(sorted(m for m in sys.modules if m.split('.')[-1] in ('loop', 'replay', 'run_state', 'agents', "
            "'prioritized', 'hindsight', 'episode_buffer', 'sum_tree', 'agent_policy')))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_a_checkpoint_of_format_1_is_refused_with_the_reason(tmp_path):
    import torch

    torch.save({"format_version": 1, "config": {}}, tmp_path / "checkpoint.pt")
    with pytest.raises(CheckpointError, match="checkpoint of format 1; this version reads format 2 only"):
        checkpoint.load(tmp_path)
    torch.save({"something": "else"}, tmp_path / "checkpoint.pt")
    with pytest.raises(CheckpointError, match="is not a zarm-train checkpoint"):
        checkpoint.load(tmp_path)
