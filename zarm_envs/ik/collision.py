"""Collision avoidance for the Cartesian controller: mink's collision limit reduced to its active rows, and
the height levels above which a guarded geom's pairs need not be checked at all."""

from __future__ import annotations

import bisect
import copy
from collections.abc import Iterable, Mapping, Sequence
from typing import NamedTuple

import mink
import mujoco
import numpy as np


class GeomPair(NamedTuple):
    """One guarded geom and one obstacle geom, with what the limit needs of their bodies."""

    geom1: int
    geom2: int
    body1: int
    body2: int
    moves1: bool
    """Whether geom1's body moves (a body welded to the world has no Jacobian)."""
    moves2: bool


class ActiveRowsCollisionAvoidanceLimit(mink.CollisionAvoidanceLimit):
    """mink's CollisionAvoidanceLimit that returns only the rows of pairs within the detection distance.

    Same distances, normals, Jacobians and bounds as mink's (`tests/ik/test_collision.py` compares them),
    with less Python per call: pair ids are plain ints, a geom on a static body (the table) contributes no
    Jacobian, and pairs beyond the detection distance leave no row (mink keeps them as +inf rows).

    Args:
        model: the robot's MuJoCo model.
        **kwargs: mink.CollisionAvoidanceLimit's arguments (geom_pairs, distances [m], gain, ...).
    """

    def __init__(self, model: mujoco.MjModel, **kwargs) -> None:
        super().__init__(model, **kwargs)
        static = {b for b in range(model.nbody) if model.body_weldid[b] == 0}
        self.pairs = [
            GeomPair(int(g1), int(g2), int(model.geom_bodyid[g1]), int(model.geom_bodyid[g2]),
                     model.geom_bodyid[g1] not in static, model.geom_bodyid[g2] not in static)
            for g1, g2 in self.geom_id_pairs
        ]
        self._fromto_buffer, self._normal_buffer = np.empty(6), np.empty(3)
        self._jac1_buffer, self._jac2_buffer = np.empty((3, model.nv)), np.empty((3, model.nv))

    def restricted_to(self, pairs: Iterable[GeomPair]) -> ActiveRowsCollisionAvoidanceLimit:
        """A copy of this limit that checks only `pairs` (the buffers are shared)."""
        subset = copy.copy(self)
        subset.pairs = list(pairs)
        return subset

    def compute_qp_inequalities(self, configuration: mink.Configuration, dt: float) -> mink.Constraint:
        """mink's constraint G dq <= h without the rows of distant pairs (dt in [s])."""
        rows, bounds = self.active_rows(configuration, dt)
        if not rows:
            return mink.Constraint()
        return mink.Constraint(G=np.vstack(rows), h=np.array(bounds))

    def active_rows(self, configuration: mink.Configuration, dt: float) -> tuple[list[np.ndarray], list[float]]:
        """The rows G_i and bounds h_i (G_i dq <= h_i) of the pairs within the detection distance."""
        model, data = self.model, configuration.data
        distmax, min_dist = self.collision_detection_distance, self.minimum_distance_from_collisions
        fromto, normal, jac1, jac2 = self._fromto_buffer, self._normal_buffer, self._jac1_buffer, self._jac2_buffer
        rows, bounds = [], []
        for g1, g2, body1, body2, moves1, moves2 in self.pairs:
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


class CollisionHeightLevels:
    """The collision limits a solve needs, by how high its TCP and target are.

    A solve whose TCP and target are both higher than a guarded geom's height skips that geom's pairs.
    There is one limit per distinct height, holding the pairs of that height and above.

    Args:
        limit: the collision limit of every guarded pair (None: the controller has none).
        guarded_geoms: names of the guarded geoms.
        heights: TCP height [m] above which a guarded geom cannot come within the detection distance of
            an obstacle: one height for all guarded geoms, or one per guarded geom name (a geom left out
            is always checked). None: every pair is always checked.
    """

    def __init__(
        self,
        limit: ActiveRowsCollisionAvoidanceLimit | None,
        guarded_geoms: Sequence[str],
        heights: float | Mapping[str, float] | None,
    ) -> None:
        self.heights = heights
        self._every_pair: list[mink.Limit] = [] if limit is None else [limit]
        self.levels: list[float] = []
        """The distinct heights [m], ascending."""
        self._limits: list[list[mink.Limit]] = []
        if heights is None or limit is None:
            return
        model = limit.model
        if isinstance(heights, Mapping):
            unknown = set(heights) - set(guarded_geoms)
            if unknown:
                raise ValueError(f"collision_free_above names geoms that are not guarded: {sorted(unknown)}")
            by_id = {model.geom(name).id: float(h) for name, h in heights.items()}
        else:
            by_id = {model.geom(name).id: float(heights) for name in guarded_geoms}
        guarded_ids = {model.geom(name).id for name in guarded_geoms}
        pair_heights = [max(by_id.get(g, np.inf) for g in pair[:2] if g in guarded_ids) for pair in limit.pairs]
        for height in sorted(set(pair_heights)):
            self.levels.append(height)
            self._limits.append([limit.restricted_to(p for p, h in zip(limit.pairs, pair_heights) if h >= height)])

    def limits_at(self, low: float) -> list[mink.Limit]:
        """The collision limits of a solve whose TCP and target are no lower than `low` [m]."""
        if self.heights is None:
            return self._every_pair
        level = bisect.bisect_left(self.levels, low)
        return self._limits[level] if level < len(self.levels) else []
