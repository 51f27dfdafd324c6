"""Input files: every malformed input gives an error naming the file and the problem; output fields."""

import json

import numpy as np
import pytest
import yaml

import calibration
from calibration.errors import DatasetError, TargetError
from calibration.io import flange_poses, read_dataset
from calibration.pipeline import calibrate, detect_dataset
from calibration.transforms import transform_error

from .conftest import BOARD, TAG
from .dataset import make_dataset


@pytest.fixture
def tag_dir(tmp_path):
    folder = tmp_path / "data"
    scenario = make_dataset(folder, TAG, n_views=8)
    return folder, scenario


def _edit_csv(folder, fn):
    path = folder / "robot_poses.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(fn(lines)) + "\n")


def test_missing_image_is_named(tag_dir):
    folder, _ = tag_dir
    (folder / "images" / "003.png").unlink()
    with pytest.raises(DatasetError, match=r"robot_poses.csv: row 4: image 'images/003.png' not found"):
        read_dataset(folder)


def test_unreadable_image_is_named(tag_dir):
    folder, _ = tag_dir
    (folder / "images" / "002.png").write_bytes(b"not a png")
    with pytest.raises(DatasetError, match=r"002.png: cannot be read as an image \(row 3 of robot_poses.csv\)"):
        detect_dataset(read_dataset(folder))


def test_image_of_the_wrong_size_is_named(tag_dir):
    import cv2

    folder, _ = tag_dir
    cv2.imwrite(str(folder / "images" / "001.png"), np.zeros((100, 200), np.uint8))
    with pytest.raises(DatasetError, match=r"001.png: image is 200x100 but camera.yaml says 640x480"):
        detect_dataset(read_dataset(folder))


def test_csv_row_without_an_image_is_named(tag_dir):
    folder, _ = tag_dir
    _edit_csv(folder, lambda lines: lines[:3] + ["," + lines[3].split(",", 1)[1]] + lines[4:])
    with pytest.raises(DatasetError, match=r"robot_poses.csv: row 3 has no image name"):
        read_dataset(folder)


def test_bad_csv_values_are_named(tag_dir):
    folder, _ = tag_dir
    _edit_csv(folder, lambda lines: lines[:2] + [lines[2].replace(lines[2].split(",")[2], "abc", 1)] + lines[3:])
    with pytest.raises(DatasetError, match=r"robot_poses.csv: row 2: column y is not a number: 'abc'"):
        read_dataset(folder)
    _edit_csv(folder, lambda lines: ["image,x,y,z,qx,qy,qz"] + lines[1:])
    with pytest.raises(DatasetError, match=r"robot_poses.csv: header must be image,x,y,z,qx,qy,qz,qw.*missing qw"):
        read_dataset(folder)


def test_wrong_matrix_shape_is_named(tag_dir):
    folder, _ = tag_dir
    cam = yaml.safe_load((folder / "camera.yaml").read_text())
    cam["K"] = [[600, 0, 320], [0, 600, 240]]
    (folder / "camera.yaml").write_text(yaml.safe_dump(cam))
    with pytest.raises(DatasetError, match=r"camera.yaml: K must be a 3x3 list, got shape \(2, 3\)"):
        read_dataset(folder)
    cam["K"] = [[600, 0, 320], [0, 600, 240], [0, 0, 1]]
    cam["D"] = [0.1, 0.0, 0.0, 0.0]
    (folder / "camera.yaml").write_text(yaml.safe_dump(cam))
    with pytest.raises(DatasetError, match=r"camera.yaml: D must be a list of 5 numbers .* got shape \(4,\)"):
        read_dataset(folder)


def test_unknown_dictionary_is_named(tmp_path):
    folder = tmp_path / "board"
    make_dataset(folder, BOARD, n_views=6)
    t = yaml.safe_load((folder / "target.yaml").read_text())
    t["dictionary"] = "DICT_5X5_77"
    (folder / "target.yaml").write_text(yaml.safe_dump(t))
    with pytest.raises(TargetError, match=r"target.yaml: unknown dictionary 'DICT_5X5_77'; available: DICT_4X4_50"):
        read_dataset(folder)


def test_missing_files_are_named(tmp_path):
    with pytest.raises(DatasetError, match="not a folder"):
        read_dataset(tmp_path / "nope")
    with pytest.raises(DatasetError, match=r"camera.yaml: file not found"):
        read_dataset(tmp_path)
    with pytest.raises(DatasetError, match=r"calibration.yaml: file not found"):
        calibration.load(tmp_path / "calibration.yaml")


def test_fit_output_has_every_field_and_loads(tag_dir, tmp_path):
    from calibration.output import write_calibration
    from zarm_envs.twin import CameraDescription

    folder, scenario = tag_dir
    result, content = calibrate(folder)
    yaml_path, json_path, camera_path = write_calibration(tmp_path / "out" / "calibration.yaml", content)
    data = yaml.safe_load(yaml_path.read_text())
    assert data == json.loads(json_path.read_text())
    for key in ("T_base_camera", "T_flange_target"):
        assert set(data[key]) == {"matrix", "translation_m", "quaternion_xyzw"}
    assert "T_a_b maps points in frame b into frame a" in data["convention"]
    assert "OpenCV optical" in data["convention"]
    assert set(data["expected_error_1sigma"]) >= {"camera_translation_mm", "camera_rotation_deg"}
    assert set(data["residuals"]) == {"rms_px", "max_px", "holdout_rms_px", "views_used", "views_total",
                                      "closed_form_spread"}
    assert data["residuals"]["views_used"] == 8 and len(data["views"]) == 8
    assert set(data["views"][0]) == {"image", "used", "reason", "corners", "rms_px", "max_px", "holdout_rms_px"}
    assert isinstance(data["warnings"], list)
    assert set(data["mujoco_camera"]) >= {"pos", "quat_wxyz", "xyaxes", "resolution", "focalpixel",
                                          "principalpixel", "sensorsize"}
    calib = calibration.load(yaml_path)
    assert camera_path == tmp_path / "out" / "twin_camera.json"
    assert CameraDescription.load(camera_path) == calib.camera_description()  # the twin's camera file
    assert CameraDescription.from_dict({k: data["mujoco_camera"][k] for k in json.loads(camera_path.read_text())
                                        if k not in ("format", "note")}) == calib.camera_description()
    assert np.allclose(calib.T_base_camera, result.T_base_camera)
    assert np.allclose(calibration.load(json_path).T_base_camera, result.T_base_camera)
    assert transform_error(calib.T_base_camera, scenario.T_base_camera)[0] < 5e-3
    assert calib.width == 640 and calib.K.shape == (3, 3) and calib.D.shape == (5,)


def test_joint_columns_go_through_the_twin_forward_kinematics(tmp_path):
    from calibration.io import write_dataset_files
    from calibration.simulate import DEFAULT_CAMERA
    from zarm_envs.twin import HOME, ForwardKinematics

    fk = ForwardKinematics()
    q_home = HOME
    T_home = fk.T_base_flange(q_home)
    # the reference: home puts the flange at about (-0.342, -0.102, 0.320) m, tool z pointing down
    assert np.allclose(T_home[:3, 3], [-0.342, -0.102, 0.320], atol=2e-3)
    assert np.allclose(T_home[:3, 2], [0, 0, -1], atol=1e-3)
    folder = tmp_path / "joints"
    (folder / "images").mkdir(parents=True)
    (folder / "images" / "a.png").write_bytes(b"")
    (folder / "images" / "b.png").write_bytes(b"")
    q2 = q_home + 0.1
    write_dataset_files(folder, DEFAULT_CAMERA, TAG, [{"image": "images/a.png", "q": q_home},
                                                     {"image": "images/b.png", "T_base_flange": T_home, "q": q2}])
    ds = read_dataset(folder)
    assert ds.rows[0].T_base_flange is None and ds.rows[1].T_base_flange is not None
    poses = flange_poses(ds)
    assert np.allclose(poses[0], T_home, atol=1e-12)
    assert np.allclose(poses[1], T_home)  # pose columns win over joints when present


def test_import_zarm_envs_and_load_do_not_import_opencv(tmp_path):
    import subprocess
    import sys

    for code in ("import sys, zarm_envs; assert 'cv2' not in sys.modules; print('ok')",
                 ("import sys, calibration; c = calibration.load; assert 'cv2' not in sys.modules; "
                  "assert 'scipy' not in sys.modules; print('ok')")):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
        assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


def test_distorted_images_through_the_folder_pipeline(tmp_path):
    """camera.yaml with lens distortion: detection on the raw images, the fit projects through D."""
    from calibration.camera import CameraIntrinsics

    camera = CameraIntrinsics(640, 480, np.array([[605.0, 0, 318.2], [0, 598.0, 243.9], [0, 0, 1]]),
                              np.array([-0.12, 0.08, 0.001, -0.0015, 0.0]))
    folder = tmp_path / "distorted"
    scenario = make_dataset(folder, BOARD, n_views=10, seed=9, camera=camera)
    result, _ = calibrate(folder)
    t, r = transform_error(result.T_base_camera, scenario.T_base_camera)
    assert t < 1e-3 and np.degrees(r) < 0.05, (t, np.degrees(r))
    assert result.rms_px < 0.3
