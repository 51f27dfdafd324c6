"""mink limits of the Cartesian controller (`zarm_envs.ik`): a joint-speed budget shared by the IK
iterations of one control step, and mink's collision limit returning only its active rows."""

from __future__ import annotations

import mink
import mujoco
import numpy as np


class StepVelocityLimit(mink.VelocityLimit):
    """Joint speeds over a whole control step, shared by the IK iterations of that step.

    mink's VelocityLimit bounds each solve_ik call by v_max * dt, so iterating lets the joints move a
    multiple of what their speed allows in one step. This limit keeps the sum of the iterations'
    displacements within [-v_max dt, v_max dt]: `used` is the displacement already taken this step.
    """

    def __init__(self, model: mujoco.MjModel, velocities: dict[str, float]) -> None:
        super().__init__(model, velocities)
        self.used = np.zeros(len(self.indices))

    def compute_qp_inequalities(self, configuration: mink.Configuration, dt: float) -> mink.Constraint:
        if self.projection_matrix is None:
            return mink.Constraint()
        budget = dt * self.limit
        upper = np.maximum(budget - self.used, 0.0)
        lower = np.maximum(budget + self.used, 0.0)
        return mink.Constraint(G=np.vstack([self.projection_matrix, -self.projection_matrix]),
                               h=np.hstack([upper, lower]))


class ActiveRowsCollisionAvoidanceLimit(mink.CollisionAvoidanceLimit):
    """mink's CollisionAvoidanceLimit that returns only the rows of pairs within the detection distance.

    Same distances, normals, Jacobians and bounds as mink's (`tests/test_ik.py` compares them), with
    less Python per call: pair ids are plain ints, a geom on a static body (the table) contributes no
    Jacobian, and pairs beyond the detection distance leave no row (mink keeps them as +inf rows).
    """

    def __init__(self, model: mujoco.MjModel, **kwargs) -> None:
        super().__init__(model, **kwargs)
        static = {b for b in range(model.nbody) if model.body_weldid[b] == 0}
        self._pairs = [
            (int(g1), int(g2), int(model.geom_bodyid[g1]), int(model.geom_bodyid[g2]),
             model.geom_bodyid[g1] not in static, model.geom_bodyid[g2] not in static)
            for g1, g2 in self.geom_id_pairs
        ]

    def compute_qp_inequalities(self, configuration: mink.Configuration, dt: float) -> mink.Constraint:
        rows, bounds = self.active_rows(configuration, dt)
        if not rows:
            return mink.Constraint()
        return mink.Constraint(G=np.vstack(rows), h=np.array(bounds))

    def active_rows(self, configuration: mink.Configuration, dt: float) -> tuple[list[np.ndarray], list[float]]:
        """The rows G_i and bounds h_i (G_i dq <= h_i) of the pairs within the detection distance."""
        model, data = self.model, configuration.data
        distmax, min_dist = self.collision_detection_distance, self.minimum_distance_from_collisions
        fromto, normal, jac1, jac2 = self._fromto, self._normal, self._jac1, self._jac2
        rows, bounds = [], []
        for g1, g2, body1, body2, moves1, moves2 in self._pairs:
            dist = mujoco.mj_geomDistance(model, data, g1, g2, distmax, fromto)
            if abs(dist - distmax) < 1e-12:  # beyond the detection distance (mink's test)
                continue
            normal[:] = fromto[3:] - fromto[:3]
            mujoco.mju_normalize3(normal)
            row = np.zeros(model.nv)
            if moves2:
                mujoco.mj_jac(model, data, jac2, None, fromto[3:], body2)
                row += normal @ jac2
            if moves1:
                mujoco.mj_jac(model, data, jac1, None, fromto[:3], body1)
                row -= normal @ jac1
            rows.append(row if dist < 0 else -row)  # mink: sign -1 when dist >= 0
            slack = self.gain * (dist - min_dist) / dt if dist > min_dist else 0.0
            bounds.append(slack + self.bound_relaxation)
        return rows, bounds
