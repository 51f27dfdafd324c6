"""The frame task's weighted residual at a site, as mink's FrameTask computes it, without its frame lookups.

This is the one module that uses a private part of mink: its compiled Lie-group operations
(`mink.lie._lie_ops_c`, present in mink 1.3), the ones `mink.FrameTask` itself calls; hence the pin
`mink>=1.3,<1.4` in pyproject.toml.
"""

from __future__ import annotations

import mink
import mujoco
import numpy as np
from mink.lie import _lie_ops_c as mink_lie_ops


class SiteFrameResidual:
    """`task.compute_qp_residual(configuration)` for a frame task on one site (tested bit for bit).

    Args:
        task: a mink FrameTask on the site (its target, cost, gain and LM damping are read at each call).
        model: the model the task's configuration holds.
        site_id: id of the task's site in `model`.
    """

    def __init__(self, task: mink.FrameTask, model: mujoco.MjModel, site_id: int) -> None:
        if task.frame_type != "site" or model.site(task.frame_name).id != site_id:
            raise ValueError(f"the frame task must be on site {model.site(site_id).name!r}, got "
                             f"{task.frame_type} {task.frame_name!r}")
        self.task, self.model, self.site_id = task, model, site_id
        self._site_jac = np.zeros((6, model.nv))
        self._weights_are_one = bool(np.all(task.cost == 1.0) and task.gain == 1.0)

    def compute(self, configuration: mink.Configuration) -> tuple[np.ndarray, np.ndarray, float]:
        """The weighted Jacobian, the weighted error and the LM term at `configuration`."""
        task, site = self.task, self.site_id
        if task.transform_target_to_world is None:  # mink raises its TargetNotSet
            return task.compute_qp_residual(configuration)
        data = configuration.data
        xmat = data.site_xmat[site]
        mujoco.mj_jacSite(self.model, data, self._site_jac[:3], self._site_jac[3:], site)
        body_jac = mink_lie_ops.se3_rotation_adjoint_from_xmat(xmat) @ self._site_jac  # the site's body Jacobian
        frame = mink_lie_ops.xmat_xpos_to_wxyz_xyz(xmat, data.site_xpos[site])
        target = task.transform_target_to_world.wxyz_xyz
        error = mink_lie_ops.se3_rminus(target, frame)
        jacobian = -mink_lie_ops.se3_jlog(mink_lie_ops.se3_inverse_multiply(target, frame)) @ body_jac
        if self._weights_are_one:  # cost 1 and gain 1: mink's weighting multiplies by 1.0 exactly
            weighted_error, weighted_jacobian = -error, jacobian
        else:
            weighted_error = task.cost * (-task.gain * error)
            weighted_jacobian = task.cost[:, None] * jacobian
        return weighted_jacobian, weighted_error, task.lm_damping * float(weighted_error @ weighted_error)
