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

import bisect
import copy
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import daqp
import mink
import mujoco
import numpy as np

from zarm_envs.ik_limits import ActiveRowsCollisionAvoidanceLimit, StepVelocityLimit

try:  # mink's compiled Lie-group operations, the ones its FrameTask calls
    from mink.lie import _lie_ops_c as _mink_lie
except ImportError:  # an older or pure-Python mink: use its public FrameTask methods
    _mink_lie = None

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
        collision_free_above: TCP height [m] above which a guarded geom cannot come within the
            detection distance of an obstacle: one height for all guarded geoms, or one per guarded geom
            name (a geom left out is always checked). A geom's pairs are skipped for a whole `solve`
            while the TCP and its target are higher (None: every pair is always evaluated).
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
        collision_free_above: float | Mapping[str, float] | None = None,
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
        self.collision_limit: list[mink.Limit] = []
        self._guarded_geoms = tuple(guarded_geoms)
        if guarded_geoms and obstacle_geoms:
            self.collision_limit.append(
                ActiveRowsCollisionAvoidanceLimit(
                    model,
                    geom_pairs=[(list(guarded_geoms), list(obstacle_geoms))],
                    minimum_distance_from_collisions=settings.collision_distance,
                    collision_detection_distance=settings.collision_detection_distance,
                )
            )
        self.collision_free_above = collision_free_above
        self._q = model.qpos0.copy()
        self._posture_error = np.zeros(model.nv)
        self._no_rows = np.zeros((0, model.nv))
        self._site_jac = np.zeros((6, model.nv))
        self._frame_weights_are_one = bool(np.all(self.frame_task.cost == 1.0) and self.frame_task.gain == 1.0)
        # The posture task's constant parts: its Hessian term cost^2 (plus the QP damping), its gradient
        # cost^2 * gain * (q - q_posture), and the weight cost * gain of its residual.
        posture_cost = np.broadcast_to(self.posture_task.cost, (model.nv,)).astype(np.float64)
        self._hessian_diagonal = posture_cost**2 + settings.damping
        self._posture_pull = posture_cost**2 * self.posture_task.gain
        self._posture_weight = posture_cost * self.posture_task.gain
        vector_types = {int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)}
        if not all(int(t) in vector_types for t in model.jnt_type):  # q (-) q' is then a plain difference
            raise ValueError("CartesianController needs a model with hinge and slide joints only")
        limit = self.limits[0]
        self._gain_upper = limit.gain * limit.upper  # unlimited joints: gain x mjMAXVAL, clipped in _box
        self._gain_lower = limit.gain * limit.lower
        self._speed_budget = np.full(model.nv, _DAQP_INF)  # joint speed x control_dt per dof
        self._speed_budget[self.iteration_velocity_limit.indices] = control_dt * self.iteration_velocity_limit.limit

    @property
    def collision_free_above(self) -> float | Mapping[str, float] | None:
        """TCP height(s) [m] above which guarded geoms skip the collision limit (see the class)."""
        return self._collision_free_above

    @collision_free_above.setter
    def collision_free_above(self, heights: float | Mapping[str, float] | None) -> None:
        # The pairs a solve checks are those whose height is >= the lower of the TCP and target heights:
        # one limit per distinct height, holding the pairs of that height and above.
        levels: list[float] = []
        limits: list[list[mink.Limit]] = []
        if heights is not None and self.collision_limit:
            if isinstance(heights, Mapping):
                unknown = set(heights) - set(self._guarded_geoms)
                if unknown:
                    raise ValueError(f"collision_free_above names geoms that are not guarded: {sorted(unknown)}")
                by_id = {self.model.geom(name).id: float(h) for name, h in heights.items()}
            else:
                by_id = {self.model.geom(name).id: float(heights) for name in self._guarded_geoms}
            guarded_ids = {self.model.geom(name).id for name in self._guarded_geoms}
            limit = self.collision_limit[0]
            pair_heights = [max(by_id.get(g, np.inf) for g in pair[:2] if g in guarded_ids) for pair in limit._pairs]
            for height in sorted(set(pair_heights)):
                subset = copy.copy(limit)
                subset._pairs = [pair for pair, h in zip(limit._pairs, pair_heights) if h >= height]
                levels.append(height)
                limits.append([subset])
        self._collision_free_above, self._guard_heights, self._guard_limits = heights, levels, limits

    def _collision_limits_at(self, low: float) -> list[mink.Limit]:
        """The collision limits of a solve whose TCP and target are no lower than `low` [m]."""
        if self._collision_free_above is None:
            return self.collision_limit
        level = bisect.bisect_left(self._guard_heights, low)
        return self._guard_limits[level] if level < len(self._guard_heights) else []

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
        target_pos = np.asarray(target_pos, dtype=np.float64)
        self.frame_task.set_target(mink.SE3(wxyz_xyz=np.concatenate([np.asarray(target_quat, float), target_pos])))
        data = self.configuration.data
        tcp = data.site_xpos[self._tcp]
        error = mujoco.mju_dist3(tcp, target_pos)
        iterations = 0
        cap = s.max_iterations if max_iterations is None else max_iterations
        tol = s.tolerance if tolerance is None else tolerance
        general_limits = self._collision_limits_at(min(float(tcp[2]), float(target_pos[2])))
        q_seed = np.asarray(q_seed, dtype=np.float64)
        self.step_velocity_limit.used[:] = 0.0
        while error >= tol and iterations < cap:
            displacement = self.qp_displacement(speed_limit, general_limits)
            if displacement is None:  # infeasible limits (e.g. seeded in contact): keep the best so far
                break
            np.add(data.qpos, displacement, out=data.qpos)  # integration, for hinge and slide joints
            self.configuration.update()
            if speed_limit == "step":
                self.step_velocity_limit.used[:] = data.qpos[self._qadr] - q_seed
            iterations += 1
            previous, error = error, mujoco.mju_dist3(tcp, target_pos)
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
        # Objective: the frame task's weighted residual and the posture task's. The posture residual is
        # -cost * gain * (q - q_posture) (hinge and slide joints: q (-) q' is q - q') and its Jacobian is I.
        jac, err, mu = self.frame_residual()
        posture_error = np.subtract(configuration.data.qpos, self.posture_task.target_q, out=self._posture_error)
        if self.posture_task.lm_damping:  # mink's LM term on the weighted residual (0 by default)
            weighted = self._posture_weight * posture_error
            mu += self.posture_task.lm_damping * float(weighted @ weighted)
        hessian = jac.T @ jac
        hessian.flat[:: len(hessian) + 1] += self._hessian_diagonal + mu
        gradient = self._posture_pull * posture_error
        gradient -= err @ jac
        # Bounds: the configuration limit, then the joint speeds over dt.
        lower, upper = self._box(speed_limit)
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
            lower = np.append(lower, np.full(len(rows), -_DAQP_INF))
        else:
            matrix = self._no_rows
        x, _, exitflag, _ = daqp.solve(hessian, gradient, matrix, upper, lower)
        return np.asarray(x) if exitflag > 0 else None

    def frame_residual(self) -> tuple[np.ndarray, np.ndarray, float]:
        """The frame task's weighted Jacobian, weighted error and LM term at the current configuration.

        Equal to `self.frame_task.compute_qp_residual(self.configuration)` (tested bit for bit): the same
        operations on the TCP site, without mink's per-call frame lookups.
        """
        task = self.frame_task
        if _mink_lie is None or task.transform_target_to_world is None:
            return task.compute_qp_residual(self.configuration)
        data = self.configuration.data
        xmat = data.site_xmat[self._tcp]
        mujoco.mj_jacSite(self.model, data, self._site_jac[:3], self._site_jac[3:], self._tcp)
        body_jac = _mink_lie.se3_rotation_adjoint_from_xmat(xmat) @ self._site_jac  # the site's body Jacobian
        frame = _mink_lie.xmat_xpos_to_wxyz_xyz(xmat, data.site_xpos[self._tcp])
        target = task.transform_target_to_world.wxyz_xyz
        error = _mink_lie.se3_rminus(target, frame)
        jacobian = -_mink_lie.se3_jlog(_mink_lie.se3_inverse_multiply(target, frame)) @ body_jac
        if self._frame_weights_are_one:  # cost 1 and gain 1: mink's weighting multiplies by 1.0 exactly
            weighted_error, weighted_jacobian = -error, jacobian
        else:
            weighted_error = task.cost * (-task.gain * error)
            weighted_jacobian = task.cost[:, None] * jacobian
        return weighted_jacobian, weighted_error, task.lm_damping * float(weighted_error @ weighted_error)

    def _box(self, speed_limit: str) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds on each joint's displacement this iteration [rad].

        The configuration limit (gain x distance to each limit, as mink's ConfigurationLimit) intersected
        with the joint speeds over dt.
        """
        gain_q = self.limits[0].gain * self.configuration.data.qpos
        upper, lower = self._gain_upper - gain_q, self._gain_lower - gain_q
        if speed_limit == "iteration":  # the speed budget is at most daqp's infinity
            return np.maximum(lower, -self._speed_budget, out=lower), np.minimum(upper, self._speed_budget, out=upper)
        np.minimum(upper, _DAQP_INF, out=upper)
        np.maximum(lower, -_DAQP_INF, out=lower)
        if speed_limit == "step":
            used = np.zeros_like(self._speed_budget)
            used[self.step_velocity_limit.indices] = self.step_velocity_limit.used
            lower = np.maximum(lower, np.minimum(-self._speed_budget - used, 0.0))
            upper = np.minimum(upper, np.maximum(self._speed_budget - used, 0.0))
        return lower, upper
