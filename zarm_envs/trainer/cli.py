"""Command lines: ``zarm-train`` (train or resume a run) and ``zarm-eval`` (success rate, optional GIF)."""

from __future__ import annotations

import argparse
import ast
import dataclasses
import shutil
import sys
from pathlib import Path
from typing import Any

from zarm_envs.errors import ZArmEnvsError
from zarm_envs.trainer.checkpoint import CHECKPOINT_NAME
from zarm_envs.trainer.config import PRESETS, RESUME_OVERRIDABLE, TrainConfig, field_docs, preset_values
from zarm_envs.trainer.config_reference import flag, setting_flags
from zarm_envs.trainer.errors import ConfigError, TrainerError


def parse_keyword(text: str) -> tuple[str, Any]:
    """``KEY=VALUE`` -> (KEY, VALUE), the value read as a Python literal (True, 0.5, [1, 2]) or else kept as text."""
    key, sep, value = text.partition("=")
    if not sep or not key.isidentifier():
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE with KEY a keyword name, got {text!r}")
    try:
        return key, ast.literal_eval(value)
    except (ValueError, SyntaxError):
        return key, value


def _describe(values: dict[str, Any]) -> str:
    """Field values as the flags that set them, e.g. ``--polyak 0.995 --hidden 400 300``."""
    return " ".join(setting_flags(key, value) for key, value in values.items())


def _train_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="zarm-train",
        description="Train DDPG / TD3 / SAC with HER or prioritized HER (PHER) on a goal env.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    docs = field_docs(TrainConfig)
    defaults = TrainConfig()
    for f in dataclasses.fields(TrainConfig):
        name = flag(f.name)
        default = getattr(defaults, f.name)
        # SUPPRESS: only flags given on the command line appear in the namespace (needed for --resume).
        kwargs = {"help": f"{docs.get(f.name, '')} (default: {default})", "default": argparse.SUPPRESS}
        if isinstance(default, bool):
            parser.add_argument(name, action=argparse.BooleanOptionalAction, **kwargs)
        elif isinstance(default, tuple):
            parser.add_argument(name, type=int, nargs="+", metavar="WIDTH", **kwargs)
        elif isinstance(default, dict):
            parser.add_argument(name, type=parse_keyword, nargs="+", metavar="KEY=VALUE", **kwargs)
        else:
            parser.add_argument(name, type=type(default), **kwargs)
    parser.add_argument("--preset", metavar="NAME", default=None,
                        help=f"start a new run from a named group of settings ({', '.join(PRESETS)}); flags given "
                             f"beside it win (drlib: {_describe(PRESETS['drlib'])})")
    parser.add_argument("--resume", metavar="RUN_DIR_OR_CHECKPOINT", default=None,
                        help="continue a run from its checkpoint (the stored config is used; only "
                             f"{', '.join(flag(name) for name in RESUME_OVERRIDABLE)} may be given)")
    parser.add_argument("--overwrite", action="store_true",
                        help="start a fresh run even if --run-dir already holds a checkpoint (it is replaced at "
                             "the first epoch; the old tb/ event files are removed at the start)")
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    return parser


def train_main(argv: list[str] | None = None) -> int:
    """Entry point of ``zarm-train``; returns the exit status (130 after Ctrl-C, 2 on a bad argument)."""
    args = vars(_train_parser().parse_args(argv))
    resume = args.pop("resume")
    overwrite = args.pop("overwrite")
    preset = args.pop("preset")
    if "hidden" in args:
        args["hidden"] = tuple(args["hidden"])
    if "env_kwargs" in args:
        args["env_kwargs"] = dict(args["env_kwargs"])
    from zarm_envs.trainer.loop import convergence_line, train
    from zarm_envs.trainer.run_state import config_for_resume

    try:
        if resume is not None and preset is not None:
            raise ConfigError(f"--preset {preset} applies to a new run only; a resumed run keeps the config stored "
                              f"in its checkpoint")
        if preset is not None:
            args = preset_values(preset) | args
        if resume is not None:
            cfg, payload = config_for_resume(resume, args)
            print(f"resuming {cfg.run_dir} at epoch {payload['progress']['epoch']} cycle {payload['progress']['cycle']}")
        else:
            cfg, payload = TrainConfig(**args).validate(), None
            if not cfg.run_dir:
                cfg.run_dir = cfg.default_run_dir()
            existing = Path(cfg.run_dir) / CHECKPOINT_NAME
            if existing.exists() and not overwrite:
                raise TrainerError(f"run folder {cfg.run_dir} already holds a checkpoint ({existing}); pass "
                                   f"--resume {cfg.run_dir} to continue it or --overwrite to start over")
            if overwrite and (Path(cfg.run_dir) / "tb").is_dir():
                shutil.rmtree(Path(cfg.run_dir) / "tb")  # else TensorBoard shows the old run under the same tags
        result = train(cfg, resume_payload=payload)
    except TrainerError as exc:
        print(f"zarm-train: error: {exc}", file=sys.stderr)
        return 2
    except ZArmEnvsError as exc:  # raised by the env (e.g. SimulationUnstableError), not by the trainer
        print(f"zarm-train: error: the env failed: {type(exc).__name__}: {exc}\n(the run's last checkpoint, if "
              f"any, is unchanged; a resume replays the same episode)", file=sys.stderr)
        return 2
    last = result.history[-1] if result.history else {}
    readout = convergence_line(cfg, result.history)
    print(f"run folder: {result.run_dir} (progress.csv, curve.png, checkpoint.pt"
          f"{', tb/' if cfg.tensorboard else ''}); epochs done: {len(result.history)}; "
          f"last test success: {last.get('test_success', float('nan')):.2f}{f' ({readout})' if readout else ''}")
    return 130 if result.interrupted else 0


def _eval_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="zarm-eval", description="Success rate of a trained checkpoint.")
    parser.add_argument("checkpoint", help="checkpoint.pt or the run folder holding it")
    parser.add_argument("--episodes", type=int, default=50, help="deterministic episodes (default: 50)")
    parser.add_argument("--seed", type=int, default=12345, help="seed of the evaluation resets (default: 12345)")
    parser.add_argument("--gif", default=None, help="write the first --gif-episodes episodes to this GIF")
    parser.add_argument("--gif-episodes", type=int, default=3, help="episodes in the GIF (default: 3)")
    parser.add_argument("--camera", default=None, help="camera_name for the GIF (zarm envs: overview, front, side, top)")
    parser.add_argument("--device", default="cpu", help="torch device (default: cpu)")
    parser.add_argument("--env-kwargs", type=parse_keyword, nargs="+", metavar="KEY=VALUE", default=[],
                        help="evaluate with these gym.make keywords on top of the run's own (e.g. a policy "
                             "trained on the twin, evaluated with real_time=True)")
    return parser


def eval_main(argv: list[str] | None = None) -> int:
    """Entry point of ``zarm-eval``: prints the success rate; returns the exit status."""
    args = _eval_parser().parse_args(argv)
    from zarm_envs.trainer.evaluate import evaluate_checkpoint

    try:
        success, n = evaluate_checkpoint(args.checkpoint, episodes=args.episodes, seed=args.seed, gif=args.gif,
                                         gif_episodes=args.gif_episodes, camera=args.camera, device=args.device,
                                         env_kwargs=dict(args.env_kwargs))
    except ZArmEnvsError as exc:  # the trainer's errors and the env's (e.g. a RenderError for --gif)
        print(f"zarm-eval: error: {exc}", file=sys.stderr)
        return 2
    print(f"success {success:.3f} over {n} episodes")
    if args.gif:
        print(f"wrote {Path(args.gif)}")
    return 0


def main() -> None:
    """``python -m zarm_envs.trainer``: same as zarm-train."""
    raise SystemExit(train_main())
