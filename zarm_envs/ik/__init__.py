"""Cartesian control of an arm's TCP by mink differential IK, split as mink splits it.

- `controller`: `CartesianController.solve`, the iterate-until-reached loop, and its `IKResult`;
- `qp`: one iteration's QP (`mink.solve_ik`'s, assembled for daqp);
- `frame_residual`: the frame task's residual at a site (mink's, without its frame lookups);
- `limits`: the joint-speed budget of a whole control step;
- `collision`: mink's collision limit reduced to its active rows, and the height levels above which a
  guarded geom's pairs are skipped;
- `settings`: tolerances and weights.
"""

from zarm_envs.ik.collision import ActiveRowsCollisionAvoidanceLimit, CollisionHeightLevels, GeomPair
from zarm_envs.ik.controller import CartesianController, IKResult
from zarm_envs.ik.frame_residual import SiteFrameResidual
from zarm_envs.ik.limits import StepVelocityLimit
from zarm_envs.ik.qp import DisplacementQP
from zarm_envs.ik.settings import SPEED_LIMITS, IKSettings

__all__ = [
    "SPEED_LIMITS",
    "ActiveRowsCollisionAvoidanceLimit",
    "CartesianController",
    "CollisionHeightLevels",
    "DisplacementQP",
    "GeomPair",
    "IKResult",
    "IKSettings",
    "SiteFrameResidual",
    "StepVelocityLimit",
]
