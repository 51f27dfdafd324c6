"""One control step of the Z-Arm twin: the plan IK hands to the servos, and the profile that streams it.

`ZArmS622.plan_step` returns a `StepPlan` (joint start and target, finger set-point, IK result, TCP
target); `ZArmS622.execute` streams it as the `ServoSetpoints` of a servo profile, `linear_ramp` today.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from zarm_envs.ik import IKResult

SERVO_PERIOD_SUBSTEPS = 2
"""Physics substeps per streamed joint set-point (4 ms; the controller streams ServoJ set-points every 8 ms)."""


@dataclass(frozen=True, eq=False)  # eq=False: plans hold arrays, compare their fields
class StepPlan:
    """One control step as IK planned it, for `ZArmS622.execute` to stream to the servos.

    Attributes:
        joint_start: commanded arm joint positions at the start of the step [rad].
        joint_target: arm joint positions IK found for the TCP target [rad].
        finger_setpoint: finger travel set-point [m]; None leaves the fingers' set-point as it is.
        ik: the IK result `joint_target` comes from.
        tcp_target: the TCP position IK aimed at [m, base frame].
    """

    joint_start: np.ndarray
    joint_target: np.ndarray
    finger_setpoint: float | None
    ik: IKResult
    tcp_target: np.ndarray

    def __post_init__(self) -> None:
        if self.joint_start.shape != (6,) or self.joint_target.shape != (6,) or self.tcp_target.shape != (3,):
            raise ValueError(f"a StepPlan needs 6 joint start and target positions and a 3D TCP target, got shapes "
                             f"{self.joint_start.shape}, {self.joint_target.shape} and {self.tcp_target.shape}")


class ServoSetpoints(NamedTuple):
    """The joint set-points streamed over one control step, one row per set-point."""

    positions: np.ndarray
    """Joint position set-points [rad], shape (k, 6)."""
    velocities: np.ndarray
    """Velocity feed-forward of each set-point [rad/s], shape (k, 6)."""
    substeps: list[int]
    """Physics substeps each set-point is held (they sum to the step's substeps)."""


def linear_ramp(joint_start: np.ndarray, joint_target: np.ndarray, n_substeps: int, timestep: float) -> ServoSetpoints:
    """A linear ramp from `joint_start` to `joint_target` [rad], one set-point per servo period.

    Each set-point carries the ramp's velocity as feed-forward, except the last, which holds the target
    at zero velocity so the arm settles on it. `timestep` is the physics timestep [s].
    """
    fractions, substeps = _ramp_schedule(n_substeps)
    joint_step = joint_target - joint_start
    positions = joint_start + fractions * joint_step
    positions[-1] = joint_target
    velocities = np.empty_like(positions)
    np.divide(joint_step, n_substeps * timestep, out=velocities[:-1])
    velocities[-1] = 0.0
    return ServoSetpoints(positions, velocities, list(substeps))


@functools.lru_cache(maxsize=16)
def _ramp_schedule(n_substeps: int) -> tuple[np.ndarray, tuple[int, ...]]:
    """The ramp's fractions of the way, (periods, 1), and the substeps each set-point is held (per step length)."""
    periods = max(1, n_substeps // SERVO_PERIOD_SUBSTEPS)
    fractions = (np.arange(1, periods + 1) / periods)[:, None]
    fractions.flags.writeable = False
    substeps = (SERVO_PERIOD_SUBSTEPS,) * (periods - 1) + (n_substeps - SERVO_PERIOD_SUBSTEPS * (periods - 1),)
    return fractions, substeps
