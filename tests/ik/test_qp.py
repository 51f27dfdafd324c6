"""The displacement QP is mink's: each iteration matches `mink.solve_ik` with the same limits."""

from __future__ import annotations

import mink
import mujoco
import numpy as np
import pytest

from tests.ik.conftest import set_random_state
from zarm_envs.ik import CartesianController


@pytest.mark.parametrize("speed_limit", ["iteration", "step", "none"])
def test_qp_step_equals_mink_solve_ik(controller, speed_limit: str) -> None:
    rng = np.random.default_rng(7)
    active_collision_rows = 0
    for _ in range(60):
        set_random_state(controller, rng)
        controller.step_velocity_limit.used[:] = rng.uniform(-0.1, 0.1, 6) if speed_limit == "step" else 0.0
        limits = controller.limits_for(speed_limit)
        active_collision_rows += sum(
            not limit.compute_qp_inequalities(controller.configuration, controller.control_dt).inactive
            for limit in controller.collision_limit
        )
        expected = mink.solve_ik(
            controller.configuration, controller.tasks, controller.control_dt, "daqp",
            damping=controller.settings.damping, limits=limits,
        ) * controller.control_dt
        ours = controller.qp.displacement(controller.configuration, speed_limit, controller.collision_limit)
        assert ours is not None
        np.testing.assert_allclose(ours, expected, atol=1e-9, rtol=1e-7)
    assert active_collision_rows > 0, "no sample exercised the collision rows"


def test_qp_step_with_posture_lm_damping_equals_mink(controller) -> None:
    """The posture task's Levenberg-Marquardt term (0 by default) enters as in mink."""
    rng = np.random.default_rng(9)
    controller.posture_task.lm_damping = 1e4  # large enough that a missing term would show
    try:
        for _ in range(20):
            set_random_state(controller, rng)
            expected = mink.solve_ik(
                controller.configuration, controller.tasks, controller.control_dt, "daqp",
                damping=controller.settings.damping, limits=controller.limits_for("iteration"),
            ) * controller.control_dt
            ours = controller.qp.displacement(controller.configuration, "iteration", controller.collision_limit)
            np.testing.assert_allclose(ours, expected, atol=1e-9, rtol=1e-7)
    finally:
        controller.posture_task.lm_damping = 0.0


def test_qp_refuses_models_with_free_or_ball_joints() -> None:
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body><freejoint name="free"/><geom size="0.1"/><site name="tcp"/></body>'
        '<body pos="1 0 0"><joint name="hinge"/><geom size="0.1"/></body></worldbody></mujoco>'
    )
    with pytest.raises(ValueError) as error:
        CartesianController(model, "tcp", ["hinge"], [1.0], 0.04, [0.0])
    expected = "the IK QP needs a model with hinge and slide joints only, got free or ball joints ['free']"
    assert str(error.value) == expected
