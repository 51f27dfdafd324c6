"""Diagnostics of a set of views: rotation diversity of the flange poses, spread of closed-form estimates."""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from zarm_envs.rotations import rotation_angle, rotation_distance


def rotation_diversity(T_base_flange: Sequence[np.ndarray]) -> tuple[float, float]:
    """Largest rotation between two flange poses [deg], and how non-parallel the relative rotation axes are.

    Returns:
        (max_pairwise_deg, axis_spread): axis_spread is the ratio of the second to the first singular value
        of the stacked unit axes of all relative rotations above 5 deg (0: all about one axis).
    """
    Rs = [T[:3, :3] for T in T_base_flange]
    best, axes = 0.0, []
    for i in range(len(Rs)):
        for j in range(i + 1, len(Rs)):
            R_rel = Rs[i].T @ Rs[j]
            ang = rotation_angle(R_rel)
            best = max(best, ang)
            if ang > np.radians(5.0):
                w = cv2.Rodrigues(R_rel)[0].ravel()
                axes.append(w / np.linalg.norm(w))
    if len(axes) < 2:
        return float(np.degrees(best)), 0.0
    s = np.linalg.svd(np.asarray(axes), compute_uv=False)
    return float(np.degrees(best)), float(s[1] / s[0])


def closed_form_spread(Ts: list[np.ndarray]) -> tuple[float, float]:
    """Largest pairwise distance [mm] and angle [deg] between several estimates of one transform."""
    mm = deg = 0.0
    for i in range(len(Ts)):
        for j in range(i + 1, len(Ts)):
            mm = max(mm, float(np.linalg.norm(Ts[i][:3, 3] - Ts[j][:3, 3])) * 1e3)
            deg = max(deg, float(np.degrees(rotation_distance(Ts[i][:3, :3], Ts[j][:3, :3]))))
    return mm, deg
