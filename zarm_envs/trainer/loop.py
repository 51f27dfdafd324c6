"""The training loop: collect an episode, train on relabelled prioritized batches, evaluate, log, checkpoint.

One epoch = ``cycles_per_epoch`` cycles; one cycle = ``episodes_per_cycle`` exploration episodes stored in the
replay (and in the normaliser's statistics, with HER-relabelled goals), then ``updates_per_cycle`` gradient
steps, then one target-network update. After every epoch: ``n_test_episodes`` deterministic test episodes, a
row in progress.csv / TensorBoard / curve.png, and an atomic checkpoint. Ctrl-C finishes the current cycle,
saves a checkpoint that records the position inside the epoch, and returns; ``--resume`` continues exactly
there (replay buffer, priorities, normalisers, optimisers and every random state are restored).
"""

from __future__ import annotations

import dataclasses
import random
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from zarm_envs.trainer import checkpoint
from zarm_envs.trainer.agents import Agent, make_agent
from zarm_envs.trainer.config import TrainConfig, config_from_dict
from zarm_envs.trainer.convergence import convergence_report, moving_average
from zarm_envs.trainer.envs import EnvSpec, describe, make_env, reward_fn, seed_for
from zarm_envs.trainer.errors import ConfigError, TrainerError
from zarm_envs.trainer.logging import RunLogger
from zarm_envs.trainer.noise import colored_gaussian
from zarm_envs.trainer.normalizer import Normalizer
from zarm_envs.trainer.prioritized import Prioritizer, make_prioritizer
from zarm_envs.trainer.replay import EpisodeReplay, HerSampler

TRAIN_STREAM, TEST_STREAM = 0, 1


class Inputs:
    """Turns raw (observation, goal) into the networks' input: clip, normalise, concatenate."""

    def __init__(self, spec: EnvSpec, cfg: TrainConfig) -> None:
        self.clip_obs = cfg.clip_obs
        self.obs_norm = Normalizer(spec.obs_dim, cfg.norm_eps, cfg.norm_clip)
        self.goal_norm = Normalizer(spec.goal_dim, cfg.norm_eps, cfg.norm_clip)

    def __call__(self, obs: np.ndarray, goal: np.ndarray) -> np.ndarray:
        obs = np.clip(obs, -self.clip_obs, self.clip_obs)
        goal = np.clip(goal, -self.clip_obs, self.clip_obs)
        return np.concatenate([self.obs_norm.normalize(obs), self.goal_norm.normalize(goal)], axis=-1)

    def update(self, obs: np.ndarray, goal: np.ndarray) -> None:
        """Add raw observations and (relabelled) goals to the running statistics."""
        self.obs_norm.update(np.clip(obs, -self.clip_obs, self.clip_obs))
        self.goal_norm.update(np.clip(goal, -self.clip_obs, self.clip_obs))

    def state_dict(self) -> dict[str, Any]:
        return {"obs": self.obs_norm.state_dict(), "goal": self.goal_norm.state_dict()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.obs_norm.load_state_dict(state["obs"])
        self.goal_norm.load_state_dict(state["goal"])


@dataclass
class Progress:
    """Counters and history: everything about where the run stands."""

    epoch: int = 0
    """Completed epochs."""
    cycle: int = 0
    """Completed cycles inside the current epoch."""
    env_steps: int = 0
    updates: int = 0
    episodes: int = 0
    wall_s: float = 0.0
    """Training wall clock so far, summed over sessions [s]."""
    history: list[dict[str, Any]] = field(default_factory=list)
    epoch_acc: dict[str, float] = field(default_factory=dict)
    """Running sums of the current epoch (train successes, losses, timing)."""


@dataclass
class RunResult:
    """What ``train`` returns."""

    run_dir: Path
    history: list[dict[str, Any]]
    interrupted: bool
    """The run stopped before its planned epochs (Ctrl-C, or a ``stop_after_*`` limit); resumable."""
    stopped_by_user: bool = False
    """The stop was a Ctrl-C (SIGINT), not a ``stop_after_*`` limit: a caller looping over runs should stop."""


@dataclass
class Run:
    """Every live object of a run, built from a config."""

    cfg: TrainConfig
    env: Any
    test_env: Any
    spec: EnvSpec
    agent: Agent
    replay: EpisodeReplay
    sampler: HerSampler
    prioritizer: Prioritizer
    inputs: Inputs
    rng: np.random.Generator
    progress: Progress


def build_run(cfg: TrainConfig) -> Run:
    """Seed everything and construct envs, agent, replay, prioritizer and normalisers from ``cfg``."""
    cfg.validate()
    if cfg.device.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(f"device {cfg.device!r} requested but torch sees no CUDA device; use --device cpu")
    torch.set_num_threads(cfg.torch_threads)
    random.seed(cfg.seed)
    np.random.seed(cfg.seed % 2**32)
    torch.manual_seed(cfg.seed)
    env, test_env = make_env(cfg.env, **cfg.env_kwargs), make_env(cfg.env, **cfg.env_kwargs)
    spec = describe(env)
    replay = EpisodeReplay(cfg.buffer_size, spec.horizon, spec.obs_dim, spec.goal_dim, spec.action_dim)
    sampler = HerSampler(replay, reward_fn(env), cfg.her_strategy, cfg.her_k, cfg.her_next_goal_terminal,
                         cfg.n_step, cfg.gamma)
    prioritizer = make_prioritizer(cfg.replay, replay.capacity, cfg.resolved_alpha(), cfg.priority_eps,
                                   cfg.rank_sort_every)
    agent = make_agent(spec.obs_dim + spec.goal_dim, spec.action_dim, spec.max_action, cfg)
    return Run(cfg, env, test_env, spec, agent, replay, sampler, prioritizer, Inputs(spec, cfg),
               np.random.default_rng(cfg.seed), Progress())


def rollout(run: Run, env: Any, seed: int, explore: bool) -> tuple[dict[str, np.ndarray], float]:
    """One full episode; returns its arrays (obs, ag with T + 1 rows; g, actions with T) and final success."""
    T = run.spec.horizon
    obs, _ = env.reset(seed=seed)
    _check_finite(obs, seed, 0)
    o, ag, g, actions = [obs["observation"]], [obs["achieved_goal"]], [], []
    info: dict[str, Any] = {}
    coloured = explore and run.cfg.noise_beta > 0
    noise = colored_gaussian(run.cfg.noise_beta, T, run.spec.action_dim, run.rng) if coloured else None
    for t in range(T):
        x = run.inputs(obs["observation"][None], obs["desired_goal"][None])
        step_noise = None if noise is None else noise[t:t + 1]
        action = run.agent.act(x, explore, run.rng, step_noise)[0].astype(np.float32)
        g.append(obs["desired_goal"])
        obs, _, terminated, truncated, info = env.step(action)
        _check_finite(obs, seed, t + 1)
        o.append(obs["observation"])
        ag.append(obs["achieved_goal"])
        actions.append(action)
        if (terminated or truncated) and t < T - 1:
            raise TrainerError(f"episode ended at step {t + 1} of {T}; the trainer needs fixed-length episodes")
    episode = {"obs": np.array(o), "ag": np.array(ag), "g": np.array(g), "actions": np.array(actions)}
    return episode, float(info.get("is_success", 0.0))


def _check_finite(obs: dict[str, np.ndarray], seed: int, step: int) -> None:
    """An env that returns NaN or inf (e.g. a physics blow-up) stops the run before it reaches the buffer."""
    for key in ("observation", "achieved_goal", "desired_goal"):
        if not np.all(np.isfinite(obs[key])):
            raise TrainerError(f"the env returned a non-finite {key} at step {step} of the episode reset with seed "
                               f"{seed}: {np.asarray(obs[key]).tolist()}; nothing of this episode was stored")


def evaluate(run: Run, env: Any, n_episodes: int, first_seed_index: int, stream: int = TEST_STREAM) -> float:
    """Mean final success of ``n_episodes`` deterministic episodes (seeds from the given stream)."""
    if n_episodes == 0:
        return float("nan")
    successes = [rollout(run, env, seed_for(run.cfg.seed, stream, first_seed_index + i), explore=False)[1]
                 for i in range(n_episodes)]
    return float(np.mean(successes))


def train_step(run: Run) -> dict[str, float]:
    """Sample a prioritized batch, relabel it, take one gradient step, write the priorities back."""
    cfg, agent = run.cfg, run.agent
    indices, weights = run.prioritizer.sample(cfg.batch_size, run.rng)
    batch = run.sampler.batch(indices, run.rng)
    with update_precision(cfg):
        td_abs, metrics = agent.update(
            x=agent.tensor(run.inputs(batch.obs, batch.goal)),
            action=agent.tensor(batch.action),
            reward=agent.tensor(batch.reward),
            next_x=agent.tensor(run.inputs(batch.next_obs, batch.goal)),
            weight=agent.tensor(weights),
            terminal=None if batch.terminal is None else agent.tensor(batch.terminal),
            discount=None if batch.discount is None else agent.tensor(batch.discount),
        )
    if not np.all(np.isfinite(td_abs)):
        p = run.progress
        raise TrainerError(f"the critic diverged: non-finite TD error at update {p.updates + 1} (epoch {p.epoch + 1}, "
                           f"cycle {p.cycle + 1}); the last checkpoint, if any, is untouched. Try a lower "
                           f"--lr-critic (now {cfg.lr_critic}) or check the env's rewards")
    run.prioritizer.update(batch.indices, td_abs)
    return metrics


def update_precision(cfg: TrainConfig):
    """The autocast context of a gradient update: bfloat16 hidden-layer products for precision "bf16"."""
    device_type = torch.device(cfg.device).type
    return torch.autocast(device_type, dtype=torch.bfloat16, enabled=cfg.precision == "bf16")


def beta_at(cfg: TrainConfig, env_steps: int, horizon: int) -> float:
    """IS exponent annealed linearly from beta0 to 1 over the planned env steps of the whole run."""
    planned = cfg.epochs * cfg.cycles_per_epoch * cfg.episodes_per_cycle * horizon
    return cfg.beta0 + (1.0 - cfg.beta0) * min(1.0, env_steps / planned)


def run_cycle(run: Run) -> None:
    """Collect episodes, train, update the targets; accumulate the epoch's statistics."""
    cfg, p, acc = run.cfg, run.progress, run.progress.epoch_acc
    t0 = time.perf_counter()
    for _ in range(cfg.episodes_per_cycle):
        episode, success = rollout(run, run.env, seed_for(cfg.seed, TRAIN_STREAM, p.episodes), explore=True)
        new = run.replay.store_episode(**episode)
        run.prioritizer.add(new)
        relabelled = run.sampler.batch(new, run.rng)  # normaliser statistics include relabelled goals
        run.inputs.update(relabelled.obs, relabelled.goal)
        p.episodes += 1
        p.env_steps += run.spec.horizon
        acc["train_success"] = acc.get("train_success", 0.0) + success
        acc["episodes"] = acc.get("episodes", 0.0) + 1
    t1 = time.perf_counter()
    run.prioritizer.beta = beta_at(cfg, p.env_steps, run.spec.horizon)
    for _ in range(cfg.updates_per_cycle):
        for key, value in train_step(run).items():
            acc[key] = acc.get(key, 0.0) + value
        p.updates += 1
        if cfg.target_update == "update":
            run.agent.update_targets()
    if cfg.updates_per_cycle and cfg.target_update == "cycle":
        run.agent.update_targets()
    t2 = time.perf_counter()
    acc["rollout_s"] = acc.get("rollout_s", 0.0) + (t1 - t0)
    acc["update_s"] = acc.get("update_s", 0.0) + (t2 - t1)
    acc["n_updates"] = acc.get("n_updates", 0.0) + cfg.updates_per_cycle
    p.cycle += 1


def finish_epoch(run: Run, wall_clock) -> dict[str, Any]:
    """Evaluate, build the epoch's row, reset the accumulators (``wall_clock()``: the run's wall clock [s])."""
    cfg, p, acc = run.cfg, run.progress, run.progress.epoch_acc
    t0 = time.perf_counter()
    test_success = evaluate(run, run.test_env, cfg.n_test_episodes, p.epoch * cfg.n_test_episodes)
    acc["eval_s"] = time.perf_counter() - t0
    p.wall_s = wall_clock()
    n_ep, n_up = max(acc.get("episodes", 0.0), 1.0), max(acc.get("n_updates", 0.0), 1.0)
    epoch_s = p.wall_s - acc.get("epoch_start_wall", 0.0)
    row: dict[str, Any] = {
        "epoch": p.epoch + 1, "env_steps": p.env_steps, "updates": p.updates, "episodes": p.episodes,
        "wall_s": round(p.wall_s, 3), "epoch_s": round(epoch_s, 3),
        "test_success": test_success, "train_success": acc.get("train_success", 0.0) / n_ep,
        "SPS": round(n_ep * run.spec.horizon / max(epoch_s, 1e-9), 2),
        "rollout_s": round(acc.get("rollout_s", 0.0), 3), "update_s": round(acc.get("update_s", 0.0), 3),
        "eval_s": round(acc["eval_s"], 3), "updates_per_s": round(n_up / max(acc.get("update_s", 0.0), 1e-9), 2),
        "beta": round(run.prioritizer.beta, 4), "buffer_transitions": run.replay.n_transitions,
    }
    for key, value in acc.items():
        if key.startswith("losses/"):
            row[key] = value / n_up
    curve = [r["test_success"] for r in p.history] + [test_success]
    row[f"test_success_ma{cfg.converge_window}"] = round(moving_average(curve, cfg.converge_window)[-1], 4)
    p.epoch += 1
    p.cycle = 0
    p.epoch_acc = {}
    p.history.append(row)
    return row


def convergence_line(cfg: TrainConfig, history: list[dict[str, Any]]) -> str:
    """The epoch message's convergence readout, e.g. 'MA5 0.93, >= 0.9 since epoch 12' ('' without tests)."""
    curve = [row["test_success"] for row in history]
    if cfg.n_test_episodes == 0 or not curve:
        return ""
    return convergence_report(curve, cfg.converge_success, cfg.converge_window).describe()


# --- checkpoints ----------------------------------------------------------------------------------------

def checkpoint_payload(run: Run) -> dict[str, Any]:
    """Everything needed to continue the run bit for bit."""
    return {
        "config": dataclasses.asdict(run.cfg),
        "progress": dataclasses.asdict(run.progress),
        "agent": run.agent.state_dict(),
        "inputs": run.inputs.state_dict(),
        "replay": run.replay.state_dict(),
        "prioritizer": run.prioritizer.state_dict(),
        "prioritizer_beta": run.prioritizer.beta,
        "rng": run.rng.bit_generator.state,
        "torch_rng": torch.get_rng_state(),
        "cuda_rng": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None,
        "python_rng": random.getstate(),
    }


def restore(run: Run, payload: dict[str, Any]) -> None:
    """Load a checkpoint payload into a freshly built run."""
    run.progress = Progress(**payload["progress"])
    run.agent.load_state_dict(payload["agent"])
    run.inputs.load_state_dict(payload["inputs"])
    run.replay.load_state_dict(payload["replay"])
    run.prioritizer.load_state_dict(payload["prioritizer"])
    run.prioritizer.beta = float(payload["prioritizer_beta"])
    run.rng.bit_generator.state = payload["rng"]
    torch.set_rng_state(payload["torch_rng"])
    if payload.get("cuda_rng") is not None and torch.cuda.is_available():
        torch.cuda.set_rng_state_all(payload["cuda_rng"])
    random.setstate(payload["python_rng"])


RESUME_OVERRIDABLE = ("epochs", "device", "torch_threads", "precision", "progress_bar", "tensorboard", "run_dir",
                      "converge_success", "converge_window")


def config_for_resume(path: str | Path, overrides: dict[str, Any] | None = None) -> tuple[TrainConfig, dict[str, Any]]:
    """The stored config of a checkpoint with the allowed overrides applied, and the payload.

    The resumed run writes into the folder that holds the checkpoint (not the folder stored in it, which is
    stale once a run folder is moved or copied), unless ``run_dir`` is given as an override.
    """
    payload = checkpoint.load(path)
    values = dict(payload["config"])
    values["run_dir"] = str(checkpoint.resolve(path).parent)
    for key, value in (overrides or {}).items():
        if key not in RESUME_OVERRIDABLE and value != values.get(key):
            raise ConfigError(f"--{key.replace('_', '-')} cannot change on resume (stored {values.get(key)!r}, "
                              f"given {value!r}); only {', '.join(RESUME_OVERRIDABLE)} can")
        values[key] = value
    return config_from_dict(values), payload


# --- the loop ---------------------------------------------------------------------------------------------

def train(cfg: TrainConfig, resume_payload: dict[str, Any] | None = None,
          stop_after_cycles: int | None = None, stop_after_epochs: int | None = None) -> RunResult:
    """Train until ``cfg.epochs`` epochs are complete (or Ctrl-C), checkpointing every epoch.

    Args:
        cfg: The configuration (for a resumed run, the one from ``config_for_resume``).
        resume_payload: A checkpoint payload to continue from.
        stop_after_cycles: Stop (with a checkpoint, as Ctrl-C does) after this many cycles of this call.
        stop_after_epochs: Return after this many completed epochs of this call (checkpointed as every epoch
            is). The run keeps its planned ``cfg.epochs``, so the beta schedule is the one of an uninterrupted
            run: this is how a driver trains several runs side by side one epoch at a time.

    Returns:
        The run folder, the epoch history and whether the run stopped early.
    """
    run = build_run(cfg)
    if resume_payload is not None:
        restore(run, resume_payload)
    run_dir = Path(cfg.run_dir or cfg.default_run_dir())
    ckpt_path = run_dir / checkpoint.CHECKPOINT_NAME
    logger = RunLogger(run_dir, tensorboard=cfg.tensorboard, converge_success=cfg.converge_success,
                       converge_window=cfg.converge_window)
    title = f"{cfg.env} {cfg.algo} {cfg.replay} seed {cfg.seed}"
    p = run.progress
    stop = _StopFlag()
    bar = _progress_bar(cfg, p)
    cycles_this_call = epochs_this_call = 0
    wall_at_start, session_start = p.wall_s, time.perf_counter()

    def wall_clock() -> float:
        return wall_at_start + time.perf_counter() - session_start

    try:
        with stop:
            while p.epoch < cfg.epochs:
                p.epoch_acc.setdefault("epoch_start_wall", wall_clock())
                while p.cycle < cfg.cycles_per_epoch:
                    run_cycle(run)
                    p.wall_s = wall_clock()
                    cycles_this_call += 1
                    if bar is not None:
                        bar.update(1)
                        acc = p.epoch_acc
                        test = p.history[-1]["test_success"] if p.history else float("nan")
                        bar.set_postfix(test_success=f"{test:.2f}",
                                        train_success=f"{acc['train_success'] / acc['episodes']:.2f}",
                                        SPS=f"{run.spec.horizon * acc['episodes'] / max(acc['rollout_s'] + acc['update_s'], 1e-9):.0f}")
                    if stop.requested or (stop_after_cycles is not None and cycles_this_call >= stop_after_cycles):
                        checkpoint.save(ckpt_path, checkpoint_payload(run))
                        _say(bar, f"stopped after epoch {p.epoch} and {p.cycle} cycles of epoch {p.epoch + 1}; "
                                  f"checkpoint saved to {ckpt_path}")
                        return RunResult(run_dir, p.history, interrupted=True, stopped_by_user=stop.requested)
                row = finish_epoch(run, wall_clock)
                checkpoint.save(ckpt_path, checkpoint_payload(run))
                logger.log_epoch(p.history, title)
                readout = convergence_line(cfg, p.history)
                _say(bar, f"epoch {row['epoch']}: test success {row['test_success']:.2f}"
                          f"{f' ({readout})' if readout else ''}, "
                          f"{row['env_steps']} env steps, {row['updates']} updates, {row['epoch_s']:.1f} s")
                if converged(cfg, p.history):
                    _say(bar, f"test success >= {cfg.stop_success} for {cfg.stop_patience} epochs: stopping")
                    break
                if stop.requested and p.epoch < cfg.epochs:  # Ctrl-C during the evaluation: saved just above
                    _say(bar, f"stopped after epoch {p.epoch}; checkpoint saved to {ckpt_path}")
                    return RunResult(run_dir, p.history, interrupted=True, stopped_by_user=True)
                epochs_this_call += 1
                if stop_after_epochs is not None and epochs_this_call >= stop_after_epochs and p.epoch < cfg.epochs:
                    return RunResult(run_dir, p.history, interrupted=True)
        return RunResult(run_dir, p.history, interrupted=False)
    finally:
        if bar is not None:
            bar.close()
        logger.close()


def converged(cfg: TrainConfig, history: list[dict[str, Any]]) -> bool:
    """True when early stopping is on and the last stop_patience test successes are all >= stop_success."""
    last = history[-cfg.stop_patience:]
    return cfg.stop_success > 0 and len(last) == cfg.stop_patience and \
        all(row["test_success"] >= cfg.stop_success for row in last)


def _progress_bar(cfg: TrainConfig, p: Progress):
    if not cfg.progress_bar:
        return None
    from tqdm import tqdm

    return tqdm(total=cfg.epochs * cfg.cycles_per_epoch, initial=p.epoch * cfg.cycles_per_epoch + p.cycle,
                unit="cycle", dynamic_ncols=True)


def _say(bar, message: str) -> None:
    if bar is not None:
        bar.write(message)
    else:
        print(message, flush=True)


class _StopFlag:
    """While active, the first SIGINT (Ctrl-C) only sets ``requested``; a second one interrupts at once."""

    def __init__(self) -> None:
        self.requested = False
        self._previous = None

    def _handle(self, signum, frame) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        print("\nCtrl-C: finishing this cycle, then saving a checkpoint (Ctrl-C again to abort)", flush=True)

    def __enter__(self) -> _StopFlag:  # noqa: PYI034  (Self needs Python 3.11)
        try:
            self._previous = signal.signal(signal.SIGINT, self._handle)
        except ValueError:  # not the main thread: leave signals alone
            self._previous = None
        return self

    def __exit__(self, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
