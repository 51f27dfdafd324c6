"""Training configuration: one dataclass, one docstring per field (the CLI's help text is read from them)."""

from __future__ import annotations

import ast
import dataclasses
import inspect
import itertools
import textwrap
from dataclasses import dataclass
from functools import cache
from typing import Any

from zarm_envs.trainer.errors import ConfigError

ALGOS = ("ddpg", "td3", "sac")
REPLAYS = ("her", "pher-rank", "pher-prop")
GOAL_STRATEGIES = ("future", "final", "episode")
PRECISIONS = ("fp32", "bf16")
TARGET_UPDATES = ("cycle", "update")
INITS = ("torch", "glorot")

RESUME_OVERRIDABLE = ("epochs", "device", "torch_threads", "precision", "progress_bar", "tensorboard", "run_dir",
                      "converge_success", "converge_window")
"""The fields `zarm-train --resume` may change; every other one is the checkpoint's own."""

PRESETS: dict[str, dict[str, Any]] = {
    "drlib": {
        "her_next_goal_terminal": True,
        "target_update": "update",
        "polyak": 0.995,
        "buffer_size": 204_000,
        "lr_critic": 2e-3,
        "hidden": (400, 300),
        "init": "glorot",
    },
}
"""Named groups of field values a new run can start from (`zarm-train --preset NAME`); flags given beside it
win. ``drlib``: the settings of DRLib's single-worker HER-TD3 that differ from our defaults (next-goal
relabels terminal, per-update polyak 0.995, a buffer of the last 4,080 episodes, critic lr 2e-3, 400-300
Glorot-initialised MLPs); on PickAndPlace TD3 PHER-rank converges at epochs 176, 187 and 178 (three seeds) and
HER at 226 and 217 (a third seed not by 189), where the defaults did not by 360
(docs/studies/pickandplace-td3-drlib-recipe.md)."""


@dataclass
class TrainConfig:
    """Everything that defines a run. Defaults follow OpenAI baselines' HER (docs/training.md)."""

    env: str = "zarm_envs/FetchReach-v0"
    """Gymnasium goal-env id; `module:Id` imports `module` first (e.g. `gymnasium_robotics:FetchPush-v4`)."""
    env_kwargs: dict[str, Any] = dataclasses.field(default_factory=dict)
    """Keyword arguments of `gym.make` for the training and test envs, given as KEY=VALUE (values read as
    Python literals, else as text), e.g. `--env-kwargs real_time=True` for the twin at rated joint speeds."""
    algo: str = "td3"
    """Agent: ddpg, td3 or sac."""
    replay: str = "pher-rank"
    """Replay: her (uniform HER), pher-rank (rank-based priorities) or pher-prop (proportional priorities)."""
    seed: int = 0
    """Seed of numpy, torch and every environment reset."""
    epochs: int = 50
    """Number of epochs to train (the total, also when resuming)."""
    cycles_per_epoch: int = 50
    """Cycles per epoch; one cycle = episodes_per_cycle episodes, then updates_per_cycle gradient steps."""
    episodes_per_cycle: int = 1
    """Exploration episodes collected per cycle (1 epoch = 50 x 1 episodes x 50 steps = 2,500 env steps)."""
    updates_per_cycle: int = 40
    """Gradient steps per cycle (40 -> 2,000 updates per epoch, as baselines)."""
    batch_size: int = 256
    """Mini-batch size of every gradient step."""
    buffer_size: int = 1_000_000
    """Replay capacity in transitions (rounded down to whole episodes)."""
    n_test_episodes: int = 10
    """Deterministic test episodes at the end of every epoch."""
    hidden: tuple[int, ...] = (256, 256, 256)
    """Hidden layer widths of every actor and critic MLP."""
    init: str = "torch"
    """Initial weights of every MLP: torch (nn.Linear's default, uniform in +-1/sqrt(fan_in), biases too) or
    glorot (Glorot-uniform weights and zero biases, as OpenAI baselines' HER and DRLib)."""
    lr_actor: float = 1e-3
    """Adam learning rate of the actor."""
    lr_critic: float = 1e-3
    """Adam learning rate of the critic(s)."""
    gamma: float = 0.98
    """Discount factor; targets are clipped to [-1/(1-gamma), 0]."""
    polyak: float = 0.95
    """Target networks: theta_targ <- polyak * theta_targ + (1 - polyak) * theta, at every target_update."""
    target_update: str = "cycle"
    """When the targets are averaged: cycle (once after each cycle's updates, as baselines) or update (after
    every gradient step, as Spinning Up and DRLib, where polyak is 0.99 or 0.995)."""
    action_l2: float = 1.0
    """DDPG/TD3: weight of the L2 penalty on the actor's (normalised) actions."""
    random_eps: float = -1.0
    """Probability of a uniform random action while exploring; -1 = default (0.3 for DDPG/TD3, 0 for SAC)."""
    noise_eps: float = 0.2
    """DDPG/TD3: standard deviation of the Gaussian exploration noise, as a fraction of the action bound."""
    noise_beta: float = 0.0
    """Colour of the Gaussian exploration noise (DDPG, TD3): power spectrum 1/f^beta over each episode, unit
    variance per step. 0 = white (independent steps, baselines), 1 = pink, 2 = red (close to a random walk)."""
    td3_target_noise: float = 0.2
    """TD3: standard deviation of the target-policy smoothing noise."""
    td3_noise_clip: float = 0.5
    """TD3: clip of the target-policy smoothing noise."""
    td3_policy_delay: int = 2
    """TD3: one actor update every this many critic updates."""
    sac_alpha: float = 0.02
    """SAC: entropy coefficient; a value <= 0 means tuned automatically towards entropy -dim(A)."""
    her_strategy: str = "future"
    """HER goal selection: future (t+1..T of the same episode), final (T) or episode (1..T)."""
    her_k: float = 4.0
    """HER ratio k: a sample is relabelled with probability 1 - 1/(1+k) (k = 4 -> 0.8)."""
    her_next_goal_terminal: bool = False
    """Treat a sample relabelled with the very next achieved goal as terminal: its target is its reward (0), with
    no bootstrap, as DRLib's HER does. Off = baselines: every sample bootstraps (time limits are not terminal)."""
    n_step: int = 1
    """Length of the return in each TD target: y = sum_{i<m} gamma^i r_{t+i} + gamma^m V(s_{t+m}), m = min(n_step,
    T - t), rewards recomputed for the (relabelled) goal of the sample. 1 = the one-step target of baselines;
    n > 1 propagates the sparse reward n times faster per update but is biased towards the exploring policy
    (MHER's "n-step HER"). A sample made terminal by her_next_goal_terminal keeps its one-step target.
    SAC's target adds the entropy term of s_{t+m} only."""
    alpha: float = -1.0
    """Priority exponent; -1 = default (0.6 for both prioritizations, the seed paper's best value)."""
    beta0: float = 0.4
    """Initial IS exponent, annealed linearly to 1 over the planned env steps (all `epochs`; a resume that
    raises --epochs re-plans the rest of the schedule over the new total)."""
    priority_eps: float = 1e-6
    """Added to |TD error| to form a priority (no clipping)."""
    rank_sort_every: int = 40
    """Rank-based: re-sort the ranks after this many priority updates (and whenever new data arrived)."""
    clip_obs: float = 200.0
    """Raw observations and goals are clipped to +-clip_obs before normalisation."""
    norm_eps: float = 0.01
    """Normaliser: standard deviations below this are raised to it."""
    norm_clip: float = 5.0
    """Normaliser: normalised inputs are clipped to +-norm_clip."""
    stop_success: float = 0.0
    """Stop early once the test success has been >= this for stop_patience consecutive epochs (0 = never)."""
    stop_patience: int = 2
    """Consecutive epochs at >= stop_success before stopping early."""
    converge_success: float = 0.9
    """Convergence readout (epoch messages, progress.csv, curve.png): the level the moving average of the test
    success must reach and hold. Reporting only: it never stops a run (that is stop_success)."""
    converge_window: int = 5
    """Epochs in the trailing moving average of the convergence readout."""
    device: str = "cpu"
    """torch device: cpu, cuda or cuda:N."""
    torch_threads: int = 1
    """torch intra-op threads (1 suits a shared 2-core machine)."""
    precision: str = "fp32"
    """Matrix products of the gradient updates: fp32, or bf16 (hidden layers under torch.autocast in bfloat16;
    output layers, losses, weights and Adam stay fp32). bf16 is faster only where the CPU has AVX512-BF16 or
    AMX (or on a GPU) and changes the numbers a little; acting and evaluation are always fp32."""
    run_dir: str = ""
    """Output folder (checkpoint.pt, progress.csv, curve.png, tb/); empty = runs/<env>_<algo>_<replay>_s<seed>."""
    tensorboard: bool = True
    """Write TensorBoard event files under run_dir/tb."""
    progress_bar: bool = True
    """Show a tqdm progress bar with success rate and steps/s."""

    def resolved_random_eps(self) -> float:
        """Exploration probability of uniform random actions after applying the per-algorithm default."""
        if self.random_eps >= 0:
            return self.random_eps
        return 0.0 if self.algo == "sac" else 0.3

    def resolved_alpha(self) -> float:
        """Priority exponent after applying the default."""
        return 0.6 if self.alpha < 0 else self.alpha

    def default_run_dir(self) -> str:
        """runs/<env>_<algo>_<replay>_s<seed> with the env id made file-name safe."""
        safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in self.env)
        return f"runs/{safe}_{self.algo}_{self.replay}_s{self.seed}"

    def validate(self) -> TrainConfig:
        """Check every value; raises `ConfigError` naming the bad one and what is allowed."""
        if not isinstance(self.env_kwargs, dict) or not all(isinstance(k, str) and k.isidentifier()
                                                               for k in self.env_kwargs):
            raise ConfigError(f"env_kwargs must map keyword names to values, got {self.env_kwargs!r}")
        if "render_mode" in self.env_kwargs:
            raise ConfigError("env_kwargs may not set render_mode: training and test envs never render "
                              "(zarm-eval --gif renders its own env)")
        if self.algo not in ALGOS:
            raise ConfigError(f"unknown algo {self.algo!r}; choose one of {', '.join(ALGOS)}")
        if self.replay not in REPLAYS:
            raise ConfigError(f"unknown replay {self.replay!r}; choose one of {', '.join(REPLAYS)}")
        if self.her_strategy not in GOAL_STRATEGIES:
            raise ConfigError(f"unknown her_strategy {self.her_strategy!r}; choose one of {', '.join(GOAL_STRATEGIES)}")
        positive = ("epochs", "cycles_per_epoch", "n_step", "episodes_per_cycle", "batch_size", "buffer_size",
                    "td3_policy_delay", "rank_sort_every", "torch_threads", "stop_patience", "converge_window")
        for name in positive:
            if getattr(self, name) < 1:
                raise ConfigError(f"{name} must be >= 1, got {getattr(self, name)}")
        for name in ("updates_per_cycle", "n_test_episodes", "her_k"):
            if getattr(self, name) < 0:
                raise ConfigError(f"{name} must be >= 0, got {getattr(self, name)}")
        if not 0 < self.gamma < 1:
            raise ConfigError(f"gamma must lie in (0, 1), got {self.gamma}")
        if not 0 <= self.polyak < 1:
            raise ConfigError(f"polyak must lie in [0, 1), got {self.polyak}")
        if not 0 < self.converge_success <= 1:
            raise ConfigError(f"converge_success must lie in (0, 1], got {self.converge_success}")
        if not 0 <= self.beta0 <= 1:
            raise ConfigError(f"beta0 must lie in [0, 1], got {self.beta0}")
        if not (self.random_eps == -1 or 0 <= self.random_eps <= 1):
            raise ConfigError(f"random_eps must lie in [0, 1] (or be -1 for the default), got {self.random_eps}")
        if not (self.alpha == -1 or self.alpha >= 0):
            raise ConfigError(f"alpha must be >= 0 (or -1 for the default), got {self.alpha}")
        if not 0 <= self.stop_success <= 1:
            raise ConfigError(f"stop_success must lie in [0, 1] (0 = never stop early), got {self.stop_success}")
        for name in ("lr_actor", "lr_critic", "priority_eps", "clip_obs", "norm_eps", "norm_clip"):
            if not getattr(self, name) > 0:  # also refuses NaN
                raise ConfigError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.noise_beta != 0 and self.algo == "sac":
            raise ConfigError(f"noise_beta {self.noise_beta} applies to DDPG and TD3; SAC explores by sampling its "
                              f"own policy (leave noise_beta at 0)")
        for name in ("action_l2", "noise_eps", "noise_beta", "td3_target_noise", "td3_noise_clip"):
            if not getattr(self, name) >= 0:
                raise ConfigError(f"{name} must be >= 0, got {getattr(self, name)}")
        if not self.hidden or min(self.hidden) < 1:
            raise ConfigError(f"hidden must be a non-empty list of positive widths, got {self.hidden}")
        if not (self.device == "cpu" or self.device.startswith("cuda")):
            raise ConfigError(f"unknown device {self.device!r}; use cpu, cuda or cuda:N")
        if self.target_update not in TARGET_UPDATES:
            raise ConfigError(f"unknown target_update {self.target_update!r}; choose one of {', '.join(TARGET_UPDATES)}")
        if self.init not in INITS:
            raise ConfigError(f"unknown init {self.init!r}; choose one of {', '.join(INITS)}")
        if self.precision not in PRECISIONS:
            raise ConfigError(f"unknown precision {self.precision!r}; choose one of {', '.join(PRECISIONS)}")
        return self


def preset_values(name: str) -> dict[str, Any]:
    """The field values of preset `name` (a copy); raises `ConfigError` naming an unknown preset."""
    if name not in PRESETS:
        raise ConfigError(f"unknown preset {name!r}; choose one of {', '.join(PRESETS)}")
    return dict(PRESETS[name])


@cache
def field_docs(cls: type = TrainConfig) -> dict[str, str]:
    """The attribute docstring of each dataclass field, read from the class source."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
    body = tree.body[0].body  # type: ignore[attr-defined]
    docs: dict[str, str] = {}
    for node, after in itertools.pairwise(body):
        if (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)
                and isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant)):
            docs[node.target.id] = str(after.value.value)
    return docs


def config_from_dict(values: dict) -> TrainConfig:
    """Build a config from a plain dict (e.g. one stored in a checkpoint); unknown keys are an error."""
    names = {f.name for f in dataclasses.fields(TrainConfig)}
    unknown = sorted(set(values) - names)
    if unknown:
        raise ConfigError(f"unknown config keys {unknown}; known: {sorted(names)}")
    values = dict(values)
    if "hidden" in values:
        values["hidden"] = tuple(int(h) for h in values["hidden"])
    return TrainConfig(**values).validate()
