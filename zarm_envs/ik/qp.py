"""The QP of one differential-IK iteration, `mink.solve_ik`'s, assembled for speed and solved by daqp.

The objective is the frame task's and the posture task's weighted residuals plus damping. The joint-limit
and joint-speed rows are all bounds on single joints, so they are merged into one box that daqp takes as
simple bounds; only the collision rows stay general (`tests/ik/test_qp.py` checks the displacement
against `mink.solve_ik`).
"""

from __future__ import annotations

from collections.abc import Sequence

import daqp
import mink
import mujoco
import numpy as np

from zarm_envs.ik.collision import ActiveRowsCollisionAvoidanceLimit
from zarm_envs.ik.frame_residual import SiteFrameResidual
from zarm_envs.ik.limits import StepVelocityLimit

DAQP_INF = 1e30
"""daqp's infinite bound."""


class DisplacementQP:
    """One IK iteration's QP for a frame task and a posture task on a model of hinge and slide joints.

    Args:
        frame_residual: the frame task's residual.
        posture_task: the posture task (its cost and gain are read once, its target and LM damping per call).
        configuration_limit: the joint limits (mink's ConfigurationLimit).
        iteration_velocity_limit: the joint speeds, bounding each iteration (speed limit "iteration").
        step_velocity_limit: the joint speeds, bounding a whole solve (speed limit "step").
        control_dt: duration of one control step [s].
        damping: Levenberg-Marquardt damping of the QP.
    """

    def __init__(
        self,
        frame_residual: SiteFrameResidual,
        posture_task: mink.PostureTask,
        configuration_limit: mink.ConfigurationLimit,
        iteration_velocity_limit: mink.VelocityLimit,
        step_velocity_limit: StepVelocityLimit,
        control_dt: float,
        damping: float,
    ) -> None:
        model = frame_residual.model
        vector_types = {int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)}
        others = [model.joint(j).name or str(j) for j, t in enumerate(model.jnt_type) if int(t) not in vector_types]
        if others:  # with hinge and slide joints only, q (-) q' is a plain difference
            raise ValueError(
                f"the IK QP needs a model with hinge and slide joints only, got free or ball joints {others}"
            )
        self.frame_residual, self.posture_task, self.control_dt = frame_residual, posture_task, control_dt
        self.configuration_limit, self.step_velocity_limit = configuration_limit, step_velocity_limit
        self._posture_error = np.zeros(model.nv)
        self._no_rows = np.zeros((0, model.nv))
        # The posture task's constant parts: its Hessian term cost^2 (plus the QP damping), its gradient
        # cost^2 * gain * (q - q_posture), and the weight cost * gain of its residual.
        posture_cost = np.broadcast_to(posture_task.cost, (model.nv,)).astype(np.float64)
        self._hessian_diagonal = posture_cost**2 + damping
        self._posture_pull = posture_cost**2 * posture_task.gain
        self._posture_weight = posture_cost * posture_task.gain
        limit = configuration_limit
        self._gain_upper = limit.gain * limit.upper  # unlimited joints: gain x mjMAXVAL, clipped in `box`
        self._gain_lower = limit.gain * limit.lower
        self._speed_budget = np.full(model.nv, DAQP_INF)  # joint speed x control_dt per dof
        self._speed_budget[iteration_velocity_limit.indices] = control_dt * iteration_velocity_limit.limit

    def displacement(
        self, configuration: mink.Configuration, speed_limit: str, general_limits: Sequence[mink.Limit]
    ) -> np.ndarray | None:
        """One differential-IK step at `configuration`: the joint displacement [rad], or None if infeasible.

        Minimises the tasks' weighted residuals plus damping, subject to the joint limits and speeds (one
        box of bounds, see `box`) and the rows of `general_limits` (collision avoidance).
        """
        dt = self.control_dt
        # Objective: the frame task's weighted residual and the posture task's. The posture residual is
        # -cost * gain * (q - q_posture) (hinge and slide joints: q (-) q' is q - q') and its Jacobian is I.
        jac, err, mu = self.frame_residual.compute(configuration)
        posture_error = np.subtract(configuration.data.qpos, self.posture_task.target_q, out=self._posture_error)
        if self.posture_task.lm_damping:  # mink's LM term on the weighted residual (0 by default)
            weighted = self._posture_weight * posture_error
            mu += self.posture_task.lm_damping * float(weighted @ weighted)
        hessian = jac.T @ jac
        hessian.flat[:: len(hessian) + 1] += self._hessian_diagonal + mu
        gradient = self._posture_pull * posture_error
        gradient -= err @ jac
        # Bounds: the configuration limit, then the joint speeds over dt.
        lower, upper = self.box(configuration, speed_limit)
        rows: list[np.ndarray] = []
        bounds: list[float] = []
        for limit in general_limits:
            if isinstance(limit, ActiveRowsCollisionAvoidanceLimit):
                limit_rows, limit_bounds = limit.active_rows(configuration, dt)
                rows += limit_rows
                bounds += limit_bounds
                continue
            constraint = limit.compute_qp_inequalities(configuration, dt)
            if not constraint.inactive:
                near = np.isfinite(constraint.h)  # mink leaves pairs beyond the detection distance at +inf
                rows += list(constraint.G[near])
                bounds += constraint.h[near].tolist()
        if rows:
            matrix = np.array(rows)
            upper = np.append(upper, bounds)
            lower = np.append(lower, np.full(len(rows), -DAQP_INF))
        else:
            matrix = self._no_rows
        x, _, exitflag, _ = daqp.solve(hessian, gradient, matrix, upper, lower)
        return np.asarray(x) if exitflag > 0 else None

    def box(self, configuration: mink.Configuration, speed_limit: str) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds on each joint's displacement this iteration [rad].

        The configuration limit (gain x distance to each limit, as mink's ConfigurationLimit) intersected
        with the joint speeds over dt: per iteration, what is left of the step's budget, or none.
        """
        gain_q = self.configuration_limit.gain * configuration.data.qpos
        upper, lower = self._gain_upper - gain_q, self._gain_lower - gain_q
        if speed_limit == "iteration":  # the speed budget is at most daqp's infinity
            return np.maximum(lower, -self._speed_budget, out=lower), np.minimum(upper, self._speed_budget, out=upper)
        np.minimum(upper, DAQP_INF, out=upper)
        np.maximum(lower, -DAQP_INF, out=lower)
        if speed_limit == "step":
            used = np.zeros_like(self._speed_budget)
            used[self.step_velocity_limit.indices] = self.step_velocity_limit.used
            lower = np.maximum(lower, np.minimum(-self._speed_budget - used, 0.0))
            upper = np.minimum(upper, np.maximum(self._speed_budget - used, 0.0))
        return lower, upper
