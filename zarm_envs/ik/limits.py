"""A joint-speed budget shared by the IK iterations of one control step (a mink limit)."""

from __future__ import annotations

import mink
import mujoco
import numpy as np


class StepVelocityLimit(mink.VelocityLimit):
    """Joint speeds over a whole control step, shared by the IK iterations of that step.

    mink's VelocityLimit bounds each solve_ik call by v_max * dt, so iterating lets the joints move a
    multiple of what their speed allows in one step. This limit keeps the sum of the iterations'
    displacements within [-v_max dt, v_max dt]: `used` is the displacement already taken this step [rad].

    Args:
        model: the robot's MuJoCo model.
        velocities: speed limit of each limited joint, by joint name [rad/s].
    """

    def __init__(self, model: mujoco.MjModel, velocities: dict[str, float]) -> None:
        super().__init__(model, velocities)
        self.used = np.zeros(len(self.indices))

    def compute_qp_inequalities(self, configuration: mink.Configuration, dt: float) -> mink.Constraint:
        """The rows +-I dq <= v_max dt -+ used of the limited joints (dt in [s])."""
        if self.projection_matrix is None:
            return mink.Constraint()
        budget = dt * self.limit
        upper = np.maximum(budget - self.used, 0.0)
        lower = np.maximum(budget + self.used, 0.0)
        return mink.Constraint(G=np.vstack([self.projection_matrix, -self.projection_matrix]),
                               h=np.hstack([upper, lower]))
