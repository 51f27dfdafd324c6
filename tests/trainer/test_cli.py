"""zarm-train / zarm-eval in subprocesses: outputs, resume, Ctrl-C, clear errors; torch stays optional."""

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch

from zarm_envs.trainer import TrainConfig
from zarm_envs.trainer.config import field_docs

ROOT = Path(__file__).resolve().parents[2]
_HAS_CUDA = torch.cuda.is_available()
SMALL = ["--env", "zarm_envs/FetchReach-v0", "--cycles-per-epoch", "2", "--updates-per-cycle", "5",
         "--batch-size", "32", "--hidden", "32", "32", "--buffer-size", "2000", "--n-test-episodes", "2",
         "--no-progress-bar"]


def run(args, **kwargs):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, *args], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=300, check=False, **kwargs)


def train_cmd(*args):
    return ["-m", "zarm_envs.trainer", *args]


def eval_cmd(*args):
    return ["-c", "import sys; from zarm_envs.trainer.cli import eval_main; sys.exit(eval_main(sys.argv[1:]))", *args]


def test_train_writes_csv_curve_tensorboard_and_checkpoint_then_resumes_and_evaluates(tmp_path):
    out = run(train_cmd(*SMALL, "--algo", "ddpg", "--replay", "her", "--epochs", "1", "--run-dir", str(tmp_path)))
    assert out.returncode == 0, out.stderr
    for name in ("progress.csv", "curve.png", "checkpoint.pt"):
        assert (tmp_path / name).is_file(), name
    assert any((tmp_path / "tb").iterdir())
    out = run(train_cmd("--resume", str(tmp_path), "--epochs", "2", "--no-progress-bar"))
    assert out.returncode == 0, out.stderr
    assert "resuming" in out.stdout
    assert "epoch 2: test success" in out.stdout and "MA5" in out.stdout  # the convergence readout
    with open(tmp_path / "progress.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["epoch"] for r in rows] == ["1", "2"]
    assert [r["env_steps"] for r in rows] == ["100", "200"]
    for key in ("updates", "wall_s", "test_success", "test_success_ma5", "SPS", "losses/qf1_loss"):
        assert key in rows[0]
    gif = tmp_path / "episodes.gif"
    out = run(eval_cmd(str(tmp_path / "checkpoint.pt"), "--episodes", "3", "--gif", str(gif), "--gif-episodes", "1"))
    assert out.returncode == 0, out.stderr
    assert "success" in out.stdout and "over 3 episodes" in out.stdout
    assert gif.stat().st_size > 1000


def test_ctrl_c_saves_a_checkpoint_and_exits_130(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    args = [sys.executable, "-m", "zarm_envs.trainer", *SMALL, "--epochs", "1000", "--run-dir", str(tmp_path)]
    proc = subprocess.Popen(args, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (tmp_path / "progress.csv").exists() and time.time() < deadline:
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "checkpoint saved" in stdout
    assert (tmp_path / "checkpoint.pt").is_file()


@pytest.mark.parametrize("args, message", [
    (["--algo", "ppo"], "unknown algo 'ppo'; choose one of ddpg, td3, sac"),
    (["--replay", "per"], "unknown replay 'per'; choose one of her, pher-rank, pher-prop"),
    (["--env", "NoSuchEnv-v9"], "unknown env id 'NoSuchEnv-v9'"),
    (["--precision", "fp16"], "unknown precision 'fp16'; choose one of fp32, bf16"),
    (["--env", "no_such_module:Foo-v0"], "cannot import module 'no_such_module'"),
    (["--resume", "/nonexistent/run"], "no checkpoint at"),
    (["--converge-success", "1.5"], "converge_success must lie in (0, 1], got 1.5"),
    (["--env-kwargs", "no_such_option=1"], "rejected the keyword arguments {'no_such_option': 1}"),
    (["--env-kwargs", "render_mode=rgb_array"], "env_kwargs may not set render_mode"),
    (["--env-kwargs", "real_time"], "expected KEY=VALUE with KEY a keyword name, got 'real_time'"),
    (["--preset", "baselines2"], "unknown preset 'baselines2'; choose one of drlib"),
    pytest.param(["--device", "cuda"], "device 'cuda' requested but torch sees no CUDA device",
                 marks=pytest.mark.skipif(_HAS_CUDA, reason="this machine has a CUDA device")),
])
def test_bad_arguments_name_the_value(tmp_path, args, message):
    out = run(train_cmd(*SMALL, "--epochs", "1", "--run-dir", str(tmp_path), *args))
    assert out.returncode == 2
    assert message in out.stderr


def test_a_preset_sets_its_fields_flags_beside_it_win_and_resume_refuses_it(tmp_path):
    from zarm_envs.trainer import checkpoint
    from zarm_envs.trainer.config import PRESETS

    out = run(train_cmd(*SMALL, "--preset", "drlib", "--polyak", "0.9", "--epochs", "1", "--run-dir", str(tmp_path),
                        "--no-tensorboard"))
    assert out.returncode == 0, out.stderr
    stored = checkpoint.load(tmp_path)["config"]
    given_beside = {"hidden", "buffer_size", "polyak"}  # SMALL sets the first two
    for key, value in PRESETS["drlib"].items():
        if key not in given_beside:
            assert (tuple(stored[key]) if isinstance(value, tuple) else stored[key]) == value, key
    assert stored["polyak"] == 0.9 and tuple(stored["hidden"]) == (32, 32) and stored["buffer_size"] == 2000
    again = run(train_cmd("--resume", str(tmp_path), "--preset", "drlib", "--epochs", "2"))
    assert again.returncode == 2 and "--preset drlib applies to a new run only" in again.stderr


def test_the_preset_help_spells_flags_that_set_the_preset_values():
    from zarm_envs.trainer.cli import _describe, _train_parser
    from zarm_envs.trainer.config import PRESETS

    for name, values in PRESETS.items():
        parsed = vars(_train_parser().parse_args(_describe(values).split()))
        parsed = {k: tuple(v) if isinstance(v, list) else v for k, v in parsed.items()
                  if k not in ("resume", "overwrite", "preset")}
        assert parsed == values, name


def test_module_colon_id_imports_the_module_first(tmp_path):
    out = run(train_cmd(*SMALL, "--env", "zarm_envs:zarm_envs/FetchReach-v0", "--epochs", "1",
                        "--updates-per-cycle", "0", "--run-dir", str(tmp_path), "--no-tensorboard"))
    assert out.returncode == 0, out.stderr


def test_import_zarm_envs_does_not_import_torch():
    out = run(["-c", "import sys, zarm_envs, zarm_envs.trainer; print('torch' in sys.modules)"])
    assert out.stdout.strip() == "False", out.stderr


def test_every_config_field_has_a_docstring():
    import dataclasses

    docs = field_docs(TrainConfig)
    missing = [f.name for f in dataclasses.fields(TrainConfig) if not docs.get(f.name)]
    assert not missing


def test_a_fresh_run_never_replaces_an_existing_checkpoint(tmp_path):
    run_dir = tmp_path / "run"
    first = run(train_cmd(*SMALL, "--epochs", "1", "--run-dir", str(run_dir)))
    assert first.returncode == 0, first.stderr
    before = (run_dir / "checkpoint.pt").read_bytes()
    second = run(train_cmd(*SMALL, "--epochs", "1", "--run-dir", str(run_dir)))
    assert second.returncode == 2 and "already holds a checkpoint" in second.stderr and "--resume" in second.stderr
    assert (run_dir / "checkpoint.pt").read_bytes() == before
    old_events = set((run_dir / "tb").iterdir())
    third = run(train_cmd(*SMALL, "--epochs", "1", "--run-dir", str(run_dir), "--overwrite"))
    assert third.returncode == 0, third.stderr
    new_events = set((run_dir / "tb").iterdir())
    assert new_events and not new_events & old_events  # TensorBoard shows only the new run


def test_env_kwargs_reach_the_envs_are_stored_and_are_fixed_on_resume_but_zarm_eval_may_override_them(tmp_path):
    from zarm_envs.trainer.cli import parse_keyword
    from zarm_envs.trainer.evaluate import evaluate_checkpoint
    from zarm_envs.trainer.loop import train
    from zarm_envs.trainer.run_state import build_run, config_for_resume

    assert parse_keyword("real_time=True") == ("real_time", True)
    assert parse_keyword("camera_name=side") == ("camera_name", "side")  # not a literal: kept as text
    cfg = TrainConfig(env="ZArmReach-v0", env_kwargs={"real_time": True}, epochs=1, cycles_per_epoch=1,
                      updates_per_cycle=2, batch_size=16, hidden=(16,), buffer_size=1000, n_test_episodes=1,
                      run_dir=str(tmp_path), tensorboard=False, progress_bar=False)
    train(cfg)
    stored, _ = config_for_resume(tmp_path)
    assert stored.env_kwargs == {"real_time": True}
    run_ = build_run(stored)
    assert run_.env.unwrapped.robot.real_time and run_.test_env.unwrapped.robot.real_time
    with pytest.raises(Exception, match="env-kwargs cannot change on resume"):
        config_for_resume(tmp_path, {"env_kwargs": {}})
    success, n = evaluate_checkpoint(tmp_path, episodes=1, env_kwargs={"real_time": False})
    assert n == 1 and 0.0 <= success <= 1.0
    with pytest.raises(Exception, match="rejected the keyword arguments {'real_time': True, 'no_such': 1}"):
        evaluate_checkpoint(tmp_path, episodes=1, env_kwargs={"no_such": 1})  # merged onto the stored ones
