"""Cartesian control of an arm's TCP through mink differential inverse kinematics (QP solver "daqp").

One `solve` call turns a TCP target pose into joint positions: it seeds mink from the commanded joints,
iterates differential IK + integrate until the TCP is within `tolerance` of the target (at most
`max_iterations`), and respects joint limits with a margin, the joint speeds over one control step, and
a minimum distance between chosen geoms (gripper, wrist) and obstacles (the table).

Each iteration solves the same QP as `mink.solve_ik` (the tasks' weighted residuals, mink's limits, solver
daqp), assembled for speed: the joint-limit and joint-speed rows are all bounds on single joints, so they
are merged into one box that daqp takes as simple bounds, and only the collision rows stay general
(`tests/test_ik.py` checks the result against `mink.solve_ik`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import daqp
import mink
import mujoco
import numpy as np

_DAQP_INF = 1e30
"""daqp's infinite bound."""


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
        if not rows:
            return mink.Constraint()
        return mink.Constraint(G=np.vstack(rows), h=np.array(bounds))


class IKResult(NamedTuple):
    """The joint positions that reach the target, and how well they do."""

    q: np.ndarray
    """Arm joint positions [rad]."""
    position_error: float
    """Distance between the TCP at `q` and the target [m]."""
    iterations: int


class CartesianController:
    """Differential IK of one TCP site with mink.

    Args:
        model: a kinematic model of the robot (and its obstacles); only its kinematics are used.
        tcp_site: name of the controlled site.
        arm_joints: names of the joints the controller drives, in the order of `q`.
        max_joint_speeds: speed limit of each arm joint [rad/s].
        control_dt: duration of one control step [s]; the speed limits bound the motion per step.
        posture: arm joint positions the posture task pulls towards [rad].
        guarded_geoms: geoms kept away from `obstacle_geoms` (names).
        obstacle_geoms: names of the obstacle geoms.
        settings: tolerances and weights.
        collision_free_above: TCP height [m] above which no guarded geom can come within the detection
            distance of an obstacle; the collision limit is skipped while the TCP and its target are
            higher (None: always evaluated).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        tcp_site: str,
        arm_joints: Sequence[str],
        max_joint_speeds: Sequence[float],
        control_dt: float,
        posture: Sequence[float],
        guarded_geoms: Sequence[str] = (),
        obstacle_geoms: Sequence[str] = (),
        settings: IKSettings = IKSettings(),
        collision_free_above: float | None = None,
    ) -> None:
        if len(max_joint_speeds) != len(arm_joints) or len(posture) != len(arm_joints):
            raise ValueError(
                f"arm_joints ({len(arm_joints)}), max_joint_speeds ({len(max_joint_speeds)}) and posture "
                f"({len(posture)}) must have the same length"
            )
        self.model, self.settings, self.control_dt = model, settings, control_dt
        self.configuration = mink.Configuration(model)
        self._qadr = np.array([model.jnt_qposadr[model.joint(j).id] for j in arm_joints])
        self._tcp = model.site(tcp_site).id

        self.frame_task = mink.FrameTask(
            tcp_site, "site", position_cost=1.0, orientation_cost=settings.orientation_cost, lm_damping=1.0
        )
        self.posture_task = mink.PostureTask(model, cost=settings.posture_cost)
        q_posture = model.qpos0.copy()
        q_posture[self._qadr] = posture
        self.posture_task.set_target(q_posture)
        self.tasks = [self.frame_task, self.posture_task]

        speeds = dict(zip(arm_joints, max_joint_speeds))
        self.step_velocity_limit = StepVelocityLimit(model, speeds)
        self.iteration_velocity_limit = mink.VelocityLimit(model, speeds)
        self.limits: list[mink.Limit] = [
            mink.ConfigurationLimit(model, gain=0.95, min_distance_from_limits=settings.joint_margin)
        ]
        self.collision_free_above = collision_free_above
        self.collision_limit: list[mink.Limit] = []
        if guarded_geoms and obstacle_geoms:
            self.collision_limit.append(
                ActiveRowsCollisionAvoidanceLimit(
                    model,
                    geom_pairs=[(list(guarded_geoms), list(obstacle_geoms))],
                    minimum_distance_from_collisions=settings.collision_distance,
                    collision_detection_distance=settings.collision_detection_distance,
                )
            )
        self._q = model.qpos0.copy()
        self._posture_error = np.zeros(model.nv)
        self._no_rows = np.zeros((0, model.nv))
        vector_types = {int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)}
        if not all(int(t) in vector_types for t in model.jnt_type):  # q (-) q' is then a plain difference
            raise ValueError("CartesianController needs a model with hinge and slide joints only")
        limit = self.limits[0]
        self._gain_upper = limit.gain * limit.upper  # unlimited joints: gain x mjMAXVAL, clipped in _box
        self._gain_lower = limit.gain * limit.lower
        self._speed_budget = np.full(model.nv, _DAQP_INF)  # joint speed x control_dt per dof
        self._speed_budget[self.iteration_velocity_limit.indices] = control_dt * self.iteration_velocity_limit.limit

    def tcp_position(self, q: np.ndarray) -> np.ndarray:
        """TCP position [m] at arm joint positions `q` (forward kinematics)."""
        self._q[self._qadr] = q
        self.configuration.update(self._q)
        return self.configuration.data.site_xpos[self._tcp].copy()

    def solve(
        self,
        q_seed: np.ndarray,
        target_pos: np.ndarray,
        target_quat: np.ndarray,
        max_iterations: int | None = None,
        speed_limit: str = "iteration",
        tolerance: float | None = None,
    ) -> IKResult:
        """Joint positions that bring the TCP to (`target_pos` [m], `target_quat` wxyz).

        Args:
            q_seed: the commanded arm joint positions the search starts from [rad].
            target_pos: TCP target position [m, model frame].
            target_quat: TCP target orientation, unit quaternion (w, x, y, z).
            max_iterations: overrides the settings' cap (e.g. for a start pose far from the seed).
            speed_limit: "iteration" bounds each solve_ik call by the joint speeds over one control step
                (mink's VelocityLimit, so a call may move a few times that); "step" bounds the whole call
                (the target is then not reached when the arm is too slow for it); "none" for a start pose.
            tolerance: overrides the settings' tolerance [m].
        """
        s = self.settings
        if speed_limit not in ("iteration", "step", "none"):
            raise ValueError(f"speed_limit must be 'iteration', 'step' or 'none', got {speed_limit!r}")
        self._q[self._qadr] = q_seed
        self.configuration.update(self._q)
        self.frame_task.set_target(
            mink.SE3.from_rotation_and_translation(mink.SO3(np.asarray(target_quat, float)), target_pos)
        )
        data = self.configuration.data
        error = float(np.linalg.norm(data.site_xpos[self._tcp] - target_pos))
        iterations = 0
        cap = s.max_iterations if max_iterations is None else max_iterations
        tol = s.tolerance if tolerance is None else tolerance
        low = min(float(data.site_xpos[self._tcp][2]), float(target_pos[2]))
        guard = self.collision_free_above is None or low <= self.collision_free_above
        general_limits = self.collision_limit if guard else []
        q_seed = np.asarray(q_seed, dtype=np.float64)
        self.step_velocity_limit.used[:] = 0.0
        while error >= tol and iterations < cap:
            displacement = self.qp_displacement(speed_limit, general_limits)
            if displacement is None:  # infeasible limits (e.g. seeded in contact): keep the best so far
                break
            self.configuration.integrate_inplace(displacement, 1.0)
            if speed_limit == "step":
                self.step_velocity_limit.used[:] = data.qpos[self._qadr] - q_seed
            iterations += 1
            previous, error = error, float(np.linalg.norm(data.site_xpos[self._tcp] - target_pos))
            if previous - error < 1e-5:  # no progress: a limit holds the TCP back
                break
        q = self.configuration.q[self._qadr].copy()
        return IKResult(q=q, position_error=error, iterations=iterations)

    def limits_for(self, speed_limit: str, guard_collisions: bool = True) -> list[mink.Limit]:
        """The mink limits one iteration of `solve` enforces (what `mink.solve_ik` would be given)."""
        velocity = {"iteration": [self.iteration_velocity_limit], "step": [self.step_velocity_limit]}
        return self.limits + velocity.get(speed_limit, []) + (self.collision_limit if guard_collisions else [])

    def qp_displacement(self, speed_limit: str, general_limits: Sequence[mink.Limit]) -> np.ndarray | None:
        """One differential-IK step at the current configuration: the joint displacement [rad], or None.

        The QP is `mink.solve_ik`'s with `limits_for(speed_limit)`: minimise the tasks' weighted
        residuals plus damping, subject to the joint limits and speeds (one box of bounds) and the rows
        of `general_limits` (collision avoidance).
        """
        configuration, dt = self.configuration, self.control_dt
        nv = configuration.model.nv
        # Objective: the frame task's weighted residual and the posture task's (its Jacobian is I).
        jac, err, mu = self.frame_task.compute_qp_residual(configuration)
        posture = self.posture_task
        qpos = configuration.data.qpos
        mujoco.mj_differentiatePos(configuration.model, self._posture_error, 1.0, posture.target_q, qpos)
        posture_err = posture.cost * (-posture.gain * self._posture_error)
        mu += posture.lm_damping * float(posture_err @ posture_err)
        hessian = jac.T @ jac
        hessian.flat[:: nv + 1] += posture.cost**2 + self.settings.damping + mu
        gradient = -(err @ jac) - posture.cost * posture_err
        # Bounds: the configuration limit, then the joint speeds over dt.
        lower, upper = self._box(speed_limit)
        rows, bounds = [], []
        for limit in general_limits:
            constraint = limit.compute_qp_inequalities(configuration, dt)
            if not constraint.inactive:
                near = np.isfinite(constraint.h)  # mink leaves pairs beyond the detection distance at +inf
                rows.append(constraint.G[near])
                bounds.append(constraint.h[near])
        if rows:
            matrix = np.vstack(rows)
            upper = np.concatenate([upper, *bounds])
            lower = np.concatenate([lower, np.full(len(matrix), -_DAQP_INF)])
        else:
            matrix = self._no_rows
        x, _, exitflag, _ = daqp.solve(hessian, gradient, matrix, upper, lower)
        return np.asarray(x) if exitflag > 0 else None

    def _box(self, speed_limit: str) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds on each joint's displacement this iteration [rad].

        The configuration limit (gain x distance to each limit, as mink's ConfigurationLimit) intersected
        with the joint speeds over dt.
        """
        limit, q = self.limits[0], self.configuration.data.qpos
        upper = np.minimum(self._gain_upper - limit.gain * q, _DAQP_INF)
        lower = np.maximum(self._gain_lower - limit.gain * q, -_DAQP_INF)
        if speed_limit == "iteration":
            return np.maximum(lower, -self._speed_budget), np.minimum(upper, self._speed_budget)
        if speed_limit == "step":
            used = np.zeros_like(self._speed_budget)
            used[self.step_velocity_limit.indices] = self.step_velocity_limit.used
            lower = np.maximum(lower, np.minimum(-self._speed_budget - used, 0.0))
            upper = np.minimum(upper, np.maximum(self._speed_budget - used, 0.0))
        return lower, upper
