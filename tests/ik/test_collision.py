"""Active-row culling gives mink's collision rows; the height levels skip only pairs that are far apart."""

from __future__ import annotations

import mink
import mujoco
import numpy as np
import pytest

from tests.ik.conftest import set_random_state
from zarm_envs.robots.zarm_s622 import HOME, TCP_DOWN_QUAT


def test_collision_rows_equal_minks(controller) -> None:
    """The active-rows collision limit gives exactly mink's finite rows, in pair order."""
    rng = np.random.default_rng(11)
    limit = controller.collision_limit[0]
    active = 0
    for _ in range(80):
        set_random_state(controller, rng)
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


def test_pairs_skipped_by_the_height_guard_are_beyond_the_detection_distance(controller) -> None:
    """A solve skips a guarded geom's pairs only where that geom cannot be near the table."""
    rng = np.random.default_rng(5)
    limit = controller.collision_limit[0]
    distmax = limit.collision_detection_distance
    model, data = controller.model, controller.configuration.data
    skipped_checked = 0
    for _ in range(150):
        tcp = rng.uniform((-0.42, -0.15, 0.02), (-0.17, 0.15, 0.12))
        q = controller.solve(HOME, tcp, TCP_DOWN_QUAT, max_iterations=200, speed_limit="none", tolerance=1e-6).q
        controller.tcp_position(q)
        checked = {pair[:2] for lim in controller.collision_levels.limits_at(tcp[2]) for pair in lim.pairs}
        for g1, g2, *_ in limit.pairs:
            if (g1, g2) not in checked:
                skipped_checked += 1
                assert mujoco.mj_geomDistance(model, data, g1, g2, distmax, None) >= distmax - 1e-12
    assert skipped_checked > 100


def test_height_guard_levels(controller) -> None:
    levels = controller.collision_levels
    everything = {pair[:2] for pair in controller.collision_limit[0].pairs}
    assert {pair[:2] for lim in levels.limits_at(min(levels.levels) - 1.0) for pair in lim.pairs} == everything
    assert levels.limits_at(max(levels.levels) + 1e-9) == []
    before = (controller.collision_free_above, list(levels.levels))
    with pytest.raises(ValueError) as error:
        controller.collision_free_above = {"no_such_geom": 0.1}
    assert str(error.value) == "collision_free_above names geoms that are not guarded: ['no_such_geom']"
    after = (controller.collision_free_above, controller.collision_levels.levels)
    assert after == before  # the refused value changed nothing
