import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from calibration.transforms import (
    check_transform,
    invert,
    make_T,
    matrix_to_quat_xyzw,
    matrix_to_rotvec,
    quat_xyzw_to_matrix,
    rotvec_to_matrix,
    transform_points,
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


def test_quaternion_is_hamilton_scalar_last():
    # 90 deg about z: x axis -> y axis
    q = np.array([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)])
    assert np.allclose(quat_xyzw_to_matrix(q) @ [1, 0, 0], [0, 1, 0])


def test_T_a_b_maps_b_into_a_and_inverts():
    T_a_b = make_T(rotvec_to_matrix([0.1, -0.4, 0.7]), [0.3, -0.2, 1.1])
    p_b = np.array([[0.1, 0.2, 0.3]])
    p_a = transform_points(T_a_b, p_b)
    assert np.allclose(p_a[0], T_a_b[:3, :3] @ p_b[0] + T_a_b[:3, 3])
    assert np.allclose(transform_points(invert(T_a_b), p_a), p_b)


def test_check_transform_rejects_bad_matrices():
    import pytest

    with pytest.raises(ValueError, match="must be 4x4, got shape"):
        check_transform(np.eye(3), "T_x")
    bad = np.eye(4)
    bad[0, 0] = 2
    with pytest.raises(ValueError, match="not a proper rotation"):
        check_transform(bad, "T_x")
