"""Tolerances and weights of the Cartesian controller, and the joint-speed modes of one solve."""

from __future__ import annotations

from dataclasses import dataclass

SPEED_LIMITS = ("iteration", "step", "none")
"""How `CartesianController.solve` bounds joint speeds: per IK iteration, over the whole step, or not at all."""


@dataclass(frozen=True)
class IKSettings:
    """Settings of `CartesianController`.

    Attributes:
        tolerance: stop iterating once the TCP position error is below this [m].
        max_iterations: cap on solve_ik iterations per control step.
        joint_margin: distance kept from every joint limit [rad].
        posture_cost: weight of the task that pulls the joints towards the posture (keep <= 1e-3: more
            fights the frame task near the workspace edge).
        orientation_cost: weight of the TCP orientation relative to its position (1 = equal).
        collision_distance: minimum distance kept between the guarded geoms and the obstacles [m].
        collision_detection_distance: distance [m] below which a guarded pair enters the QP.
        damping: Levenberg-Marquardt damping of the QP.
    """

    tolerance: float = 1e-3
    max_iterations: int = 10
    joint_margin: float = 0.05
    posture_cost: float = 1e-3
    orientation_cost: float = 1.0
    collision_distance: float = 0.003
    collision_detection_distance: float = 0.03
    damping: float = 1e-4
