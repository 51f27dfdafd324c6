"""Cartesian control of an arm's TCP through mink differential inverse kinematics (QP solver daqp).

One `solve` call turns a TCP target pose into joint positions: it seeds mink from the commanded joints,
iterates differential IK + integrate until the TCP is within `tolerance` of the target (at most
`max_iterations`), and respects joint limits with a margin, the joint speeds over one control step, and
a minimum distance between chosen geoms (gripper, wrist) and obstacles (the table). Each iteration solves
`mink.solve_ik`'s QP (`zarm_envs.ik.qp`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import mink
import mujoco
import numpy as np

from zarm_envs.ik.collision import ActiveRowsCollisionAvoidanceLimit, CollisionHeightLevels
from zarm_envs.ik.frame_residual import SiteFrameResidual
from zarm_envs.ik.limits import StepVelocityLimit
from zarm_envs.ik.qp import DisplacementQP
from zarm_envs.ik.settings import SPEED_LIMITS, IKSettings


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
        settings: IKSettings = IKSettings(),  # noqa: B008  (frozen dataclass: a shared default is safe)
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
        self.configuration_limit = mink.ConfigurationLimit(
            model, gain=0.95, min_distance_from_limits=settings.joint_margin
        )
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
        self.qp = DisplacementQP(
            SiteFrameResidual(self.frame_task, model, self._tcp), self.posture_task, self.configuration_limit,
            self.iteration_velocity_limit, self.step_velocity_limit, control_dt, settings.damping,
        )
        self.collision_free_above = collision_free_above
        self._q = model.qpos0.copy()

    @property
    def collision_free_above(self) -> float | Mapping[str, float] | None:
        """TCP height(s) [m] above which guarded geoms skip the collision limit (see the class)."""
        return self.collision_levels.heights

    @collision_free_above.setter
    def collision_free_above(self, heights: float | Mapping[str, float] | None) -> None:
        limit = self.collision_limit[0] if self.collision_limit else None
        self.collision_levels = CollisionHeightLevels(limit, self._guarded_geoms, heights)

    def tcp_position(self, q: np.ndarray) -> np.ndarray:
        """TCP position [m] at arm joint positions `q` [rad] (forward kinematics)."""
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
        if speed_limit not in SPEED_LIMITS:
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
        general_limits = self.collision_levels.limits_at(min(float(tcp[2]), float(target_pos[2])))
        q_seed = np.asarray(q_seed, dtype=np.float64)
        self.step_velocity_limit.used[:] = 0.0
        while error >= tol and iterations < cap:
            displacement = self.qp.displacement(self.configuration, speed_limit, general_limits)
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
        collision = self.collision_limit if guard_collisions else []
        return [self.configuration_limit] + velocity.get(speed_limit, []) + collision
