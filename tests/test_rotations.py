"""The one rotation module: both quaternion orders, rotation vectors, the MoveL ZYX angles, projections."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from zarm_envs.rotations import (
    check_rotation,
    matrix_to_quat_wxyz,
    matrix_to_quat_xyzw,
    matrix_to_rotvec,
    matrix_to_zyx_deg,
    nearest_rotation,
    quat_wxyz_to_matrix,
    quat_wxyz_to_xyzw,
    quat_xyzw_to_matrix,
    quat_xyzw_to_wxyz,
    rotation_angle,
    rotation_distance,
    rotvec_to_matrix,
    rotvecs_to_matrices,
    zyx_deg_to_matrix,
)

vec3 = st.tuples(*[st.floats(-3.1, 3.1)] * 3)


@settings(max_examples=200, deadline=None)
@given(vec3)
def test_rotvec_and_quaternion_round_trips(w):
    R = rotvec_to_matrix(np.array(w))
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.allclose(rotvec_to_matrix(matrix_to_rotvec(R)), R, atol=1e-9)
    q = matrix_to_quat_xyzw(R)
    assert q[3] >= 0 and np.isclose(np.linalg.norm(q), 1.0)
    assert np.allclose(quat_xyzw_to_matrix(q), R, atol=1e-12)
    q_wxyz = matrix_to_quat_wxyz(R)
    np.testing.assert_array_equal(q_wxyz, quat_xyzw_to_wxyz(q))
    np.testing.assert_array_equal(quat_wxyz_to_xyzw(q_wxyz), q)
    assert np.allclose(quat_wxyz_to_matrix(q_wxyz), R, atol=1e-12)
    angle = np.linalg.norm(w)
    assert rotation_angle(R) == pytest.approx(min(angle, 2 * np.pi - angle), abs=1e-9)


def test_quaternion_orders_are_hamilton_and_agree_with_mujoco():
    import mujoco

    s = np.sin(np.pi / 4)
    assert np.allclose(quat_xyzw_to_matrix([0.0, 0.0, s, s]) @ [1, 0, 0], [0, 1, 0])  # 90 deg about z
    assert np.allclose(quat_wxyz_to_matrix([s, 0.0, 0.0, s]) @ [1, 0, 0], [0, 1, 0])
    q = np.array([0.3, -0.5, 0.1, 0.8])
    q /= np.linalg.norm(q)
    expected = np.zeros(9)
    mujoco.mju_quat2Mat(expected, q)
    np.testing.assert_allclose(quat_wxyz_to_matrix(q), expected.reshape(3, 3), atol=1e-15)
    with pytest.raises(ValueError, match="zero or non-finite norm"):
        quat_wxyz_to_matrix([0, 0, 0, 0])


def test_vectorised_rodrigues_matches_one_at_a_time():
    w = np.random.default_rng(0).normal(size=(20, 3))
    w[18] *= 1e-10  # below the small-angle switch
    w[19] = 0.0
    np.testing.assert_allclose(rotvecs_to_matrices(w), [rotvec_to_matrix(v) for v in w], atol=1e-15)


def test_zyx_degrees_round_trip_and_gimbal_lock():
    r = zyx_deg_to_matrix(10, 20, 30)
    rz, ry, rx = np.radians([30, 20, 10])
    Rz = np.array([[np.cos(rz), -np.sin(rz), 0], [np.sin(rz), np.cos(rz), 0], [0, 0, 1]])
    Ry = np.array([[np.cos(ry), 0, np.sin(ry)], [0, 1, 0], [-np.sin(ry), 0, np.cos(ry)]])
    Rx = np.array([[1, 0, 0], [0, np.cos(rx), -np.sin(rx)], [0, np.sin(rx), np.cos(rx)]])
    np.testing.assert_allclose(r, Rz @ Ry @ Rx, atol=1e-15)
    np.testing.assert_allclose(matrix_to_zyx_deg(r), [10, 20, 30], atol=1e-12)
    locked = matrix_to_zyx_deg(zyx_deg_to_matrix(15, 90, 40))
    assert locked[0] == 0.0 and locked[1] == pytest.approx(90)
    np.testing.assert_allclose(zyx_deg_to_matrix(*locked), zyx_deg_to_matrix(15, 90, 40), atol=1e-9)


def test_nearest_rotation_distance_and_check():
    R = rotvec_to_matrix([0.2, -0.1, 0.4])
    np.testing.assert_allclose(nearest_rotation(R + 1e-3 * np.eye(3)), R, atol=2e-3)
    assert np.linalg.det(nearest_rotation(-np.eye(3))) == pytest.approx(1.0)
    assert rotation_distance(R, R @ rotvec_to_matrix([0, 0, 0.3])) == pytest.approx(0.3)
    check_rotation(R)
    with pytest.raises(ValueError, match=r"R_x must be 3x3, got shape \(4, 4\)"):
        check_rotation(np.eye(4), "R_x")
    with pytest.raises(ValueError, match="R_x is not a proper rotation"):
        check_rotation(-np.eye(3), "R_x")
