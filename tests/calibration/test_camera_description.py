"""The twin's camera description: MuJoCo's camera convention pinned by rendering a target and detecting it
(MUJOCO_GL=egl), its camera file, and `Calibration.camera_description`."""

import json

import mujoco
import numpy as np
import pytest

from calibration.camera import CameraIntrinsics
from calibration.detection import Detector
from calibration.result import Calibration
from calibration.simulate import look_at, random_target_pose
from calibration.synth import TwinRenderer, build_scene
from calibration.transforms import invert, make_T, transform_error, transform_points
from zarm_envs.rotations import rotvec_to_matrix
from zarm_envs.twin import CameraDescription

from .conftest import TAG

# principal point well off centre in both axes, fx != fy: a sign error shows as tens of pixels
OFF_CENTRE = CameraIntrinsics(640, 480, np.array([[610.0, 0, 349.3], [0, 590.0, 221.7], [0, 0, 1]]), np.zeros(5))


@pytest.fixture(scope="module")
def twin():
    T_base_camera = look_at(np.array([0.3, -0.9, 0.6]), np.array([0.0, 0.0, 0.2]))
    renderer = TwinRenderer(build_scene(TAG, OFF_CENTRE, T_base_camera, np.eye(4), arm=False), OFF_CENTRE)
    yield renderer, T_base_camera
    renderer.close()


def test_principal_point_sign_by_render_and_detect(twin):
    renderer, T_base_camera = twin
    detector = Detector(TAG)
    rng = np.random.default_rng(0)
    offsets = []
    for _ in range(6):
        T_camera_target = random_target_pose(rng, TAG, OFF_CENTRE, (0.5, 0.8), 40.0)
        renderer.set_flange(T_base_camera @ T_camera_target)
        det = detector.detect(renderer.render())
        assert det.ok
        expected = OFF_CENTRE.project(transform_points(T_camera_target, det.object_points))
        offsets.append(det.image_points - expected)
    offsets = np.concatenate(offsets)
    # OpenCV K reproduced to a tenth of a pixel: principalpixel = ((W-1)/2 - cx, (H-1)/2 - cy)
    assert np.abs(offsets.mean(axis=0)).max() < 0.1, offsets.mean(axis=0)
    assert np.abs(offsets).max() < 0.3
    cam = CameraDescription.from_opencv(T_base_camera, OFF_CENTRE.K, 640, 480)
    assert cam.principalpixel == pytest.approx((319.5 - 349.3, 239.5 - 221.7))


def test_compiled_camera_pose_is_T_base_camera(twin):
    renderer, T_base_camera = twin
    t, r = transform_error(renderer.T_base_camera(), T_base_camera)
    assert t < 1e-9 and r < 1e-6


def test_quat_and_xyaxes_agree_and_the_camera_looks_along_opencv_z():
    T = make_T(rotvec_to_matrix([0.3, -1.2, 0.4]), [0.1, 0.2, 0.3])
    cam = CameraDescription.from_opencv(T, OFF_CENTRE.K, 640, 480)
    R_q = np.zeros(9)
    mujoco.mju_quat2Mat(R_q, np.asarray(cam.quat_wxyz))
    R_q = R_q.reshape(3, 3)
    assert np.allclose(R_q[:, 0], cam.xyaxes[:3]) and np.allclose(R_q[:, 1], cam.xyaxes[3:])
    assert np.allclose(-R_q[:, 2], T[:3, 2])  # MuJoCo looks along -z, OpenCV along +z
    assert cam.focalpixel == (610.0, 590.0) and cam.resolution == (640, 480)
    assert cam.fovy_deg == pytest.approx(np.degrees(2 * np.arctan(240 / 590.0)))
    t, r = transform_error(cam.T_parent_camera, T)  # and back to the OpenCV pose and camera matrix
    assert t < 1e-12 and r < 1e-9
    np.testing.assert_allclose(cam.K, OFF_CENTRE.K, atol=1e-12)


def test_calibration_camera_description_composes_the_parent_frame_and_compiles():
    T_base_camera = look_at(np.array([-1.0, 0.2, 0.7]), np.array([-0.35, 0.0, 0.25]))
    calib = Calibration(T_base_camera, np.eye(4), OFF_CENTRE.K, np.zeros(5), 640, 480)
    T_world_base = make_T(rotvec_to_matrix([0, 0, 0.5]), [1.0, 0.5, 0.4])
    cam = calib.camera_description(T_world_base)
    xml = f"<mujoco><worldbody>{cam.mjcf_xml('calibrated')}</worldbody></mujoco>"
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    R_cv = data.cam_xmat[0].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
    t, r = transform_error(make_T(R_cv, data.cam_xpos[0]), T_world_base @ T_base_camera)
    assert t < 1e-9 and r < 1e-9
    assert np.allclose(model.cam_intrinsic[0][:2] / model.cam_sensorsize[0] * [640, 480], [610.0, 590.0])
    # camera_to_base is the inverse of base_to_camera
    p = np.array([[0.1, -0.2, 0.9]])
    assert np.allclose(calib.base_to_camera(calib.camera_to_base(p)), p)
    assert np.allclose(calib.camera_to_base(p), transform_points(T_base_camera, p))
    assert np.allclose(invert(calib.T_camera_base), T_base_camera)


def test_camera_file_round_trips_and_names_bad_fields(tmp_path):
    cam = CameraDescription.from_opencv(look_at(np.array([-1.0, 0.2, 0.7]), np.array([-0.35, 0.0, 0.25])),
                                        OFF_CENTRE.K, 640, 480)
    path = cam.save(tmp_path / "twin_camera.json")
    assert CameraDescription.load(path) == cam
    assert json.loads(path.read_text())["format"] == "zarm-twin-camera/1"
    bad = {**cam.to_dict(), "focalpixel": [610.0, -1.0]}
    path.write_text(json.dumps(bad))
    with pytest.raises(ValueError, match=r"twin_camera.json: focalpixel must be two positive numbers .*-1.0"):
        CameraDescription.load(path)
    path.write_text(json.dumps({**cam.to_dict(), "quat_wxyz": [1, 0, 0, 0.5]}))
    with pytest.raises(ValueError, match=r"quat_wxyz must be a unit quaternion"):
        CameraDescription.load(path)
    path.write_text(json.dumps({k: v for k, v in cam.to_dict().items() if k != "pos"} | {"fov": 45}))
    with pytest.raises(ValueError, match=r"missing \['pos'\], unknown \['fov'\]"):
        CameraDescription.load(path)
    path.write_text(json.dumps({**cam.to_dict(), "resolution": [640.5, 480]}))
    with pytest.raises(ValueError, match=r"resolution must be two positive whole numbers .*640.5"):
        CameraDescription.load(path)
    with pytest.raises(FileNotFoundError, match="nope.json"):
        CameraDescription.load(tmp_path / "nope.json")
