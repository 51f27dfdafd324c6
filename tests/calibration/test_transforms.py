"""4x4 rigid transforms: the T_a_b convention, inversion, validation, the chordal mean."""

import numpy as np
import pytest

from calibration.transforms import check_transform, invert, make_T, mean_transform, transform_error, transform_points
from zarm_envs.rotations import rotvec_to_matrix


def test_T_a_b_maps_b_into_a_and_inverts():
    T_a_b = make_T(rotvec_to_matrix([0.1, -0.4, 0.7]), [0.3, -0.2, 1.1])
    p_b = np.array([[0.1, 0.2, 0.3]])
    p_a = transform_points(T_a_b, p_b)
    assert np.allclose(p_a[0], T_a_b[:3, :3] @ p_b[0] + T_a_b[:3, 3])
    assert np.allclose(transform_points(invert(T_a_b), p_a), p_b)


def test_check_transform_rejects_bad_matrices():
    with pytest.raises(ValueError, match="must be 4x4, got shape"):
        check_transform(np.eye(3), "T_x")
    bad = np.eye(4)
    bad[0, 0] = 2
    with pytest.raises(ValueError, match="T_x rotation block is not a proper rotation"):
        check_transform(bad, "T_x")


def test_mean_transform_of_symmetric_perturbations_is_the_centre():
    T = make_T(rotvec_to_matrix([0.3, 0.2, -0.1]), [0.5, 0.0, 0.2])
    pair = [T @ make_T(rotvec_to_matrix(s * np.array([0.0, 0.05, 0.0])), [s * 0.01, 0, 0]) for s in (-1, 1)]
    t, r = transform_error(mean_transform(pair), T)
    assert t < 1e-12 and r < 1e-9
