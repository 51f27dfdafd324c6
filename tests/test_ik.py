"""The Cartesian controller's QP is mink's: each iteration matches `mink.solve_ik` with the same limits."""

from __future__ import annotations

import mink
import mujoco
import numpy as np
import pytest

from tests.conftest import make
from zarm_envs.ik import CartesianController
from zarm_envs.robots.zarm_s622 import TCP_DOWN_QUAT, ZArmS622


@pytest.fixture(scope="module")
def controller():
    env = make("ZArmPickAndPlace-v0")
    env.reset(seed=0)
    robot = env.unwrapped.robot
    assert isinstance(robot, ZArmS622)
    return robot.controller


def _random_state(controller, rng: np.random.Generator) -> None:
    """A random reachable configuration near the task area and a target a few cm away."""
    q = controller.solve(
        np.radians([0.0, -90.0, 90.0, -90.0, -90.0, 0.0]),
        rng.uniform((-0.42, -0.15, 0.0), (-0.17, 0.15, 0.24)),
        TCP_DOWN_QUAT, max_iterations=200, speed_limit="none", tolerance=1e-6,
    ).q
    q = q + rng.normal(0.0, 0.02, 6)
    configuration = controller.configuration
    qpos = configuration.q.copy()
    qpos[:6] = q
    configuration.update(qpos)
    target = configuration.data.site_xpos[controller._tcp] + rng.uniform(-0.06, 0.06, 3)
    target[2] = max(target[2], -0.01)  # some targets into the table: the collision rows become active
    controller.frame_task.set_target(
        mink.SE3.from_rotation_and_translation(mink.SO3(TCP_DOWN_QUAT), target)
    )


@pytest.mark.parametrize("speed_limit", ["iteration", "step", "none"])
def test_qp_step_equals_mink_solve_ik(controller, speed_limit: str) -> None:
    rng = np.random.default_rng(7)
    active_collision_rows = 0
    for _ in range(60):
        _random_state(controller, rng)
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
        ours = controller.qp_displacement(speed_limit, controller.collision_limit)
        assert ours is not None
        np.testing.assert_allclose(ours, expected, atol=1e-9, rtol=1e-7)
    assert active_collision_rows > 0, "no sample exercised the collision rows"


def test_collision_rows_equal_minks(controller) -> None:
    """The active-rows collision limit gives exactly mink's finite rows, in pair order."""
    rng = np.random.default_rng(11)
    limit = controller.collision_limit[0]
    active = 0
    for _ in range(80):
        _random_state(controller, rng)
        qpos = controller.configuration.q.copy()
        qpos[:6] += rng.normal(0.0, 0.05, 6)
        controller.configuration.update(qpos)
        reference = mink.CollisionAvoidanceLimit.compute_qp_inequalities(
            limit, controller.configuration, controller.control_dt
        )
        ours = limit.compute_qp_inequalities(controller.configuration, controller.control_dt)
        finite = np.isfinite(reference.h)
        if not finite.any():
            assert ours.inactive
            continue
        active += 1
        np.testing.assert_allclose(ours.G, reference.G[finite], atol=1e-12)
        np.testing.assert_allclose(ours.h, reference.h[finite], atol=1e-12)
    assert active > 10


def test_controller_refuses_models_with_free_or_ball_joints() -> None:
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body><freejoint/><geom size="0.1"/><site name="tcp"/></body>'
        '<body pos="1 0 0"><joint name="hinge"/><geom size="0.1"/></body></worldbody></mujoco>'
    )
    with pytest.raises(ValueError, match="hinge and slide joints only"):
        CartesianController(model, "tcp", ["hinge"], [1.0], 0.04, [0.0])


def test_pairs_skipped_by_the_height_guard_are_beyond_the_detection_distance(controller) -> None:
    """A solve skips a guarded geom's pairs only where that geom cannot be near the table."""
    rng = np.random.default_rng(5)
    limit = controller.collision_limit[0]
    distmax = limit.collision_detection_distance
    model, data = controller.model, controller.configuration.data
    skipped_checked = 0
    for _ in range(150):
        tcp = rng.uniform((-0.42, -0.15, 0.02), (-0.17, 0.15, 0.12))
        q = controller.solve(
            np.radians([0.0, -90.0, 90.0, -90.0, -90.0, 0.0]), tcp, TCP_DOWN_QUAT,
            max_iterations=200, speed_limit="none", tolerance=1e-6,
        ).q
        controller.tcp_position(q)
        checked = {pair[:2] for lim in controller._collision_limits_at(tcp[2]) for pair in lim._pairs}
        for g1, g2, *_ in limit._pairs:
            if (g1, g2) not in checked:
                skipped_checked += 1
                assert mujoco.mj_geomDistance(model, data, g1, g2, distmax, None) >= distmax - 1e-12
    assert skipped_checked > 100


def test_height_guard_levels(controller) -> None:
    everything = {pair[:2] for pair in controller.collision_limit[0]._pairs}
    lowest = min(controller._guard_heights)
    assert {pair[:2] for lim in controller._collision_limits_at(lowest - 1.0) for pair in lim._pairs} == everything
    assert controller._collision_limits_at(max(controller._guard_heights) + 1e-9) == []
    before = (controller.collision_free_above, list(controller._guard_heights))
    with pytest.raises(ValueError, match="not guarded"):
        controller.collision_free_above = {"no_such_geom": 0.1}
    assert (controller.collision_free_above, controller._guard_heights) == before  # the refused value changed nothing


def test_frame_residual_is_minks_bit_for_bit(controller) -> None:
    rng = np.random.default_rng(3)
    for _ in range(50):
        _random_state(controller, rng)
        ours = controller.frame_residual()
        reference = controller.frame_task.compute_qp_residual(controller.configuration)
        np.testing.assert_array_equal(ours[0], reference[0])
        np.testing.assert_array_equal(ours[1], reference[1])
        assert ours[2] == reference[2]


def test_qp_step_with_posture_lm_damping_equals_mink(controller) -> None:
    """The posture task's Levenberg-Marquardt term (0 by default) enters as in mink."""
    rng = np.random.default_rng(9)
    controller.posture_task.lm_damping = 1e4  # large enough that a missing term would show
    try:
        for _ in range(20):
            _random_state(controller, rng)
            expected = mink.solve_ik(
                controller.configuration, controller.tasks, controller.control_dt, "daqp",
                damping=controller.settings.damping, limits=controller.limits_for("iteration"),
            ) * controller.control_dt
            ours = controller.qp_displacement("iteration", controller.collision_limit)
            np.testing.assert_allclose(ours, expected, atol=1e-9, rtol=1e-7)
    finally:
        controller.posture_task.lm_damping = 0.0
