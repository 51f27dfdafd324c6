"""The training loop: collect episodes, train on relabelled prioritized batches, evaluate, log, checkpoint.

One epoch = ``cycles_per_epoch`` cycles; one cycle = ``episodes_per_cycle`` exploration episodes stored in the
replay (and in the normaliser's statistics, with HER-relabelled goals), then ``updates_per_cycle`` gradient
steps, then one target-network update. After every epoch: ``n_test_episodes`` deterministic test episodes, a
row in progress.csv / TensorBoard / curve.png, and an atomic checkpoint. Ctrl-C finishes the current cycle,
saves a checkpoint that records the position inside the epoch, and returns; ``--resume`` continues exactly
there (see `run_state`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from zarm_envs.trainer import checkpoint
from zarm_envs.trainer.agent_policy import collect_episode, mean_test_success
from zarm_envs.trainer.config import TrainConfig
from zarm_envs.trainer.convergence import convergence_report, moving_average
from zarm_envs.trainer.errors import TrainerError
from zarm_envs.trainer.goal_env import TRAIN_STREAM, seed_for
from zarm_envs.trainer.interrupt import StopOnCtrlC
from zarm_envs.trainer.run_outputs import Console, RunLogger
from zarm_envs.trainer.run_state import EpochTotals, Run, build_run, checkpoint_payload, restore


@dataclass
class RunResult:
    """What ``train`` returns."""

    run_dir: Path
    history: list[dict[str, Any]]
    interrupted: bool
    """The run stopped before its planned epochs (Ctrl-C, or a ``stop_after_*`` limit); resumable."""
    stopped_by_user: bool = False
    """The stop was a Ctrl-C (SIGINT), not a ``stop_after_*`` limit: a caller looping over runs should stop."""


# --- the algorithm: one gradient step, one cycle ---------------------------------------------------------

def train_step(run: Run) -> dict[str, float]:
    """Sample a prioritized, relabelled batch, take one gradient step, write the priorities back."""
    cfg, agent = run.cfg, run.agent
    batch = run.replay.sample(cfg.batch_size, run.rng)
    with update_precision(cfg):
        td_abs, metrics = agent.update(
            x=agent.tensor(run.inputs(batch.obs, batch.goal)),
            action=agent.tensor(batch.action),
            reward=agent.tensor(batch.reward),
            next_x=agent.tensor(run.inputs(batch.next_obs, batch.goal)),
            weight=agent.tensor(batch.weight),
            terminal=None if batch.terminal is None else agent.tensor(batch.terminal),
            discount=None if batch.discount is None else agent.tensor(batch.discount),
        )
    if not np.all(np.isfinite(td_abs)):
        p = run.progress
        raise TrainerError(f"the critic diverged: non-finite TD error at update {p.updates + 1} (epoch {p.epoch + 1}, "
                           f"cycle {p.cycle + 1}); the last checkpoint, if any, is untouched. Try a lower "
                           f"--lr-critic (now {cfg.lr_critic}) or check the env's rewards")
    run.replay.update_priorities(batch.indices, td_abs)
    return metrics


def update_precision(cfg: TrainConfig) -> AbstractContextManager[Any]:
    """The autocast context of a gradient update: bfloat16 hidden-layer products for precision "bf16"."""
    device_type = torch.device(cfg.device).type
    return torch.autocast(device_type, dtype=torch.bfloat16, enabled=cfg.precision == "bf16")


def beta_at(cfg: TrainConfig, env_steps: int, horizon: int) -> float:
    """IS exponent annealed linearly from beta0 to 1 over the planned env steps of the whole run."""
    planned = cfg.epochs * cfg.cycles_per_epoch * cfg.episodes_per_cycle * horizon
    return cfg.beta0 + (1.0 - cfg.beta0) * min(1.0, env_steps / planned)


def run_cycle(run: Run) -> None:
    """Collect episodes, train, update the targets; add to the epoch's totals."""
    cfg, p, totals = run.cfg, run.progress, run.progress.epoch_totals
    t0 = time.perf_counter()
    for _ in range(cfg.episodes_per_cycle):
        episode, success = collect_episode(run, run.env, seed_for(cfg.seed, TRAIN_STREAM, p.episodes), explore=True)
        relabelled = run.replay.add_episode(**episode, rng=run.rng)
        run.inputs.update(relabelled.obs, relabelled.goal)  # normaliser statistics include relabelled goals
        p.episodes += 1
        p.env_steps += run.spec.horizon
        totals.train_success += success
        totals.episodes += 1
    t1 = time.perf_counter()
    run.replay.beta = beta_at(cfg, p.env_steps, run.spec.horizon)
    for _ in range(cfg.updates_per_cycle):
        totals.add_losses(train_step(run))
        p.updates += 1
        if cfg.target_update == "update":
            run.agent.update_targets()
    if cfg.updates_per_cycle and cfg.target_update == "cycle":
        run.agent.update_targets()
    totals.rollout_s += t1 - t0
    totals.update_s += time.perf_counter() - t1
    totals.updates += cfg.updates_per_cycle
    p.cycle += 1


# --- the epoch's row and the stopping rules ------------------------------------------------------------------

def finish_epoch(run: Run, wall_clock: Callable[[], float]) -> dict[str, Any]:
    """Evaluate, build the epoch's row, reset the totals (``wall_clock()``: the run's wall clock [s])."""
    cfg, p, totals = run.cfg, run.progress, run.progress.epoch_totals
    t0 = time.perf_counter()
    test_success = mean_test_success(run, run.test_env, cfg.n_test_episodes, p.epoch * cfg.n_test_episodes)
    eval_s = time.perf_counter() - t0
    p.wall_s = wall_clock()
    n_ep, n_up = max(totals.episodes, 1), max(totals.updates, 1)
    epoch_s = p.wall_s - (totals.start_wall_s or 0.0)
    row: dict[str, Any] = {
        "epoch": p.epoch + 1, "env_steps": p.env_steps, "updates": p.updates, "episodes": p.episodes,
        "wall_s": round(p.wall_s, 3), "epoch_s": round(epoch_s, 3),
        "test_success": test_success, "train_success": totals.train_success / n_ep,
        "SPS": round(n_ep * run.spec.horizon / max(epoch_s, 1e-9), 2),
        "rollout_s": round(totals.rollout_s, 3), "update_s": round(totals.update_s, 3),
        "eval_s": round(eval_s, 3), "updates_per_s": round(n_up / max(totals.update_s, 1e-9), 2),
        "beta": round(run.replay.beta, 4), "buffer_transitions": run.replay.n_transitions,
    }
    row.update({key: value / n_up for key, value in totals.losses.items()})
    curve = [r["test_success"] for r in p.history] + [test_success]
    row[f"test_success_ma{cfg.converge_window}"] = round(moving_average(curve, cfg.converge_window)[-1], 4)
    p.epoch += 1
    p.cycle = 0
    p.epoch_totals = EpochTotals()
    p.history.append(row)
    return row


def convergence_line(cfg: TrainConfig, history: list[dict[str, Any]]) -> str:
    """The epoch message's convergence readout, e.g. 'MA5 0.93, >= 0.9 since epoch 12' ('' without tests)."""
    curve = [row["test_success"] for row in history]
    if cfg.n_test_episodes == 0 or not curve:
        return ""
    return convergence_report(curve, cfg.converge_success, cfg.converge_window).describe()


def converged(cfg: TrainConfig, history: list[dict[str, Any]]) -> bool:
    """True when early stopping is on and the last stop_patience test successes are all >= stop_success."""
    last = history[-cfg.stop_patience:]
    return cfg.stop_success > 0 and len(last) == cfg.stop_patience and \
        all(row["test_success"] >= cfg.stop_success for row in last)


# --- the loop -------------------------------------------------------------------------------------------------

def train(cfg: TrainConfig, resume_payload: dict[str, Any] | None = None,
          stop_after_cycles: int | None = None, stop_after_epochs: int | None = None) -> RunResult:
    """Train until ``cfg.epochs`` epochs are complete (or Ctrl-C), checkpointing every epoch.

    Args:
        cfg: The configuration (for a resumed run, the one from ``run_state.config_for_resume``).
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
    console = Console(cfg.epochs * cfg.cycles_per_epoch, p.epoch * cfg.cycles_per_epoch + p.cycle, cfg.progress_bar)
    cycles_this_call = epochs_this_call = 0
    wall_at_start, session_start = p.wall_s, time.perf_counter()

    def wall_clock() -> float:
        return wall_at_start + time.perf_counter() - session_start

    def stopped(message: str, by_user: bool) -> RunResult:
        console.say(message)
        return RunResult(run_dir, p.history, interrupted=True, stopped_by_user=by_user)

    try:
        with StopOnCtrlC() as stop:
            while p.epoch < cfg.epochs:
                if p.epoch_totals.start_wall_s is None:
                    p.epoch_totals.start_wall_s = wall_clock()
                while p.cycle < cfg.cycles_per_epoch:
                    run_cycle(run)
                    p.wall_s = wall_clock()
                    cycles_this_call += 1
                    totals = p.epoch_totals
                    busy_s = max(totals.rollout_s + totals.update_s, 1e-9)
                    console.cycle_done(p.history[-1]["test_success"] if p.history else float("nan"),
                                       totals.train_success / totals.episodes,
                                       run.spec.horizon * totals.episodes / busy_s)
                    if stop.requested or (stop_after_cycles is not None and cycles_this_call >= stop_after_cycles):
                        checkpoint.save(ckpt_path, checkpoint_payload(run))
                        return stopped(f"stopped after epoch {p.epoch} and {p.cycle} cycles of epoch {p.epoch + 1}; "
                                       f"checkpoint saved to {ckpt_path}", stop.requested)
                row = finish_epoch(run, wall_clock)
                checkpoint.save(ckpt_path, checkpoint_payload(run))
                logger.log_epoch(p.history, title)
                readout = convergence_line(cfg, p.history)
                console.say(f"epoch {row['epoch']}: test success {row['test_success']:.2f}"
                            f"{f' ({readout})' if readout else ''}, "
                            f"{row['env_steps']} env steps, {row['updates']} updates, {row['epoch_s']:.1f} s")
                if converged(cfg, p.history):
                    console.say(f"test success >= {cfg.stop_success} for {cfg.stop_patience} epochs: stopping")
                    break
                if stop.requested and p.epoch < cfg.epochs:  # Ctrl-C during the evaluation: saved just above
                    return stopped(f"stopped after epoch {p.epoch}; checkpoint saved to {ckpt_path}", True)
                epochs_this_call += 1
                if stop_after_epochs is not None and epochs_this_call >= stop_after_epochs and p.epoch < cfg.epochs:
                    return RunResult(run_dir, p.history, interrupted=True)
        return RunResult(run_dir, p.history, interrupted=False)
    finally:
        console.close()
        logger.close()
