"""The Z-Arm S622 twin: kinematics against the reference, IK tracking, limits, grasping, MoveL poses."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import make
from zarm_envs._paths import asset_path
from zarm_envs.envs.zarm import WORKSPACE_HIGH, WORKSPACE_LOW
from zarm_envs.robots.zarm_s622 import HOME, TCP_DOWN_QUAT, ZArmS622
from zarm_envs.scripted import policy_for
from zarm_envs.rotations import zyx_deg_to_matrix
from zarm_envs.twin import CameraDescription
from zarm_envs.twin.pose import movel_to_pose, pose_to_movel

ZARM_IDS = ["ZArmReach-v0", "ZArmPush-v0", "ZArmPickAndPlace-v0"]


def flange_pose(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    model = mujoco.MjModel.from_xml_path(str(asset_path("zarm_s622/zarm_s622.xml")))
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    site = model.site("attachment_site").id
    return data.site_xpos[site].copy(), data.site_xmat[site].reshape(3, 3).copy()


# ---------------------------------------------------------------- kinematics
def test_forward_kinematics_at_the_reference_pose():
    position, rotation = flange_pose(np.radians([0, -90, 90, -90, -90, 0]))
    np.testing.assert_allclose(position, [-0.342, -0.102, 0.320], atol=1e-3)
    np.testing.assert_allclose(rotation[:, 2], [0, 0, -1], atol=1e-6)  # tool axis down


def test_zero_pose_is_stretched_along_minus_x():
    model = mujoco.MjModel.from_xml_path(str(asset_path("zarm_s622/zarm_s622.xml")))
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    x = [data.xpos[model.body(b).id][0] for b in ("upper_arm", "forearm", "wrist1")]
    assert x == sorted(x, reverse=True)  # each joint further along -x
    np.testing.assert_allclose(data.xpos[model.body("wrist1").id][[0, 2]], [-0.52, 0.14], atol=1e-9)


def test_model_matches_the_reference_table():
    model = mujoco.MjModel.from_xml_path(str(asset_path("zarm_s622/zarm_s622.xml")))
    ranges = np.degrees(model.jnt_range)
    np.testing.assert_allclose(ranges, [[-175, 175], [-265, 85], [-162, 162], [-265, 85], [-175, 175], [-175, 175]],
                               atol=0.01)
    masses = [model.body(b).mass[0] for b in ("base", "shoulder", "upper_arm", "forearm", "wrist1", "wrist2", "wrist3")]
    np.testing.assert_allclose(masses, [0.78, 2.12, 4.81, 2.23, 1.60, 1.60, 0.54])
    key = model.key("home")
    np.testing.assert_allclose(key.qpos, HOME, atol=1e-4)
    assert all(model.body_gravcomp[2:] == 1.0)  # every moving link (the base is fixed)


def test_inertials_are_the_generated_ones():
    script = Path(__file__).resolve().parents[1] / "scripts" / "generate_zarm_s622_assets.py"
    spec = importlib.util.spec_from_file_location("generate_zarm_s622_assets", script)
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    committed = gen.committed_inertials(asset_path("zarm_s622/zarm_s622.xml").read_text())
    for name in gen.LINK_MASSES:
        assert committed[name] == gen.inertial_xml(name), name


def test_gripper_mass_and_tcp_offset():
    env = make("ZArmPickAndPlace-v0").unwrapped
    m, d = env.model, env.data
    gripper = m.body("zarm_s622/z_efg_100/gripper").id
    assert m.body_subtreemass[gripper] == pytest.approx(0.88)
    flange, tcp = m.site("zarm_s622/attachment_site").id, m.site("zarm_s622/z_efg_100/tcp").id
    assert np.linalg.norm(d.site_xpos[tcp] - d.site_xpos[flange]) == pytest.approx(0.22, abs=1e-9)


# ---------------------------------------------------------------- IK and servo tracking
def _place(env, q: np.ndarray) -> None:
    """Put the arm at rest at joint positions q (commanded = measured)."""
    robot, data = env.robot, env.data
    data.qpos[robot._arm_qpos] = q
    data.qvel[:] = 0.0
    data.ctrl[robot._arm_act] = q
    data.ctrl[robot._arm_vel_act] = 0.0
    mujoco.mj_forward(env.model, data)


def test_a_5cm_step_is_tracked_within_1mm_by_ik_and_settles_within_2mm_after_one_step():
    env = make("ZArmReach-v0").unwrapped
    env.reset(seed=0)
    robot = env.robot
    rng = np.random.default_rng(0)
    low, high = np.array(WORKSPACE_LOW), np.array(WORKSPACE_HIGH)
    ik_errors, settled = [], []
    while len(ik_errors) < 200:
        start = rng.uniform(low, high)
        direction = rng.normal(size=3)
        target = start + 0.05 * direction / np.linalg.norm(direction)
        if np.any(target < low) or np.any(target > high):
            continue
        q = robot.controller.solve(HOME, start, robot.tcp_quat, max_iterations=200, tolerance=1e-6).q
        _place(env, q)
        obs, _, _, _, info = env.step(np.r_[(target - start) / 0.05, 0.0])
        ik_errors.append(info["ik_residual"])
        settled.append(np.linalg.norm(obs["observation"][:3] - target))
    assert max(ik_errors) <= 1e-3
    assert max(settled) <= 2e-3, f"p50 {np.median(settled) * 1e3:.2f} mm, max {max(settled) * 1e3:.2f} mm"


def test_targets_outside_the_workspace_are_clipped():
    env = make("ZArmReach-v0")
    env.reset(seed=0)
    for _ in range(15):
        *_, info = env.step(np.array([-1.0, 1.0, 1.0, 0.0]))
    np.testing.assert_allclose(info["tcp_target_pos"], [WORKSPACE_LOW[0], WORKSPACE_HIGH[1], WORKSPACE_HIGH[2]])


@pytest.mark.parametrize("env_id", ["ZArmPush-v0", "ZArmPickAndPlace-v0"])
def test_random_steps_keep_joint_limits_and_table_clearance(env_id):
    env = make(env_id)
    inner = env.unwrapped
    m, d = inner.model, inner.data
    robot_bodies = {b for b in range(m.nbody) if m.body(b).name.startswith("zarm_s622/")}
    table = m.geom("table_top").id
    low, high = m.jnt_range[[m.joint(f"zarm_s622/joint{i}").id for i in range(1, 7)]].T
    rng = np.random.default_rng(0)
    worst_penetration = 0.0
    for episode in range(100):  # 100 x 50 = 5000 steps per env id, 10 000 over both
        env.reset(seed=episode)
        for _ in range(50):
            env.step(rng.uniform(-1, 1, 4))
            q = d.qpos[inner.robot._arm_qpos]
            assert np.all(q >= low - 1e-6) and np.all(q <= high + 1e-6), q
            for c in d.contact[: d.ncon]:
                if table in (c.geom1, c.geom2) and {m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]} & robot_bodies:
                    worst_penetration = max(worst_penetration, -c.dist)
    assert worst_penetration <= 0.005


# ---------------------------------------------------------------- env behaviour
def test_info_reports_joints_commanded_pose_and_ik_residual():
    env = make("ZArmPickAndPlace-v0")
    env.reset(seed=0)
    *_, info = env.step(np.array([0.3, -0.2, 0.1, 1.0], dtype=np.float32))
    assert info["joint_pos"].shape == (6,) and info["joint_cmd"].shape == (6,)
    np.testing.assert_allclose(info["tcp_target_quat"], [0, np.sqrt(0.5), np.sqrt(0.5), 0])
    np.testing.assert_allclose(info["movel_pose"][:3], info["tcp_target_pos"] * 1000)
    np.testing.assert_allclose(info["movel_pose"][3:], [180, 0, 90], atol=1e-6)
    assert 0 <= info["ik_residual"] < 1e-3 and info["ik_iterations"] >= 1


def test_invalid_tool_orientation_is_refused():
    with pytest.raises(ValueError, match="tcp_quat"):
        ZArmS622(start_tcp=(-0.3, 0, 0.1), workspace_low=WORKSPACE_LOW, workspace_high=WORKSPACE_HIGH,
                 tcp_quat=(1, 1, 0, 0))


def test_tool_orientation_is_stored_as_an_exact_unit_quaternion():
    assert abs(np.linalg.norm(TCP_DOWN_QUAT) - 1.0) < 1e-15
    robot = ZArmS622(start_tcp=(-0.3, 0, 0.1), workspace_low=WORKSPACE_LOW, workspace_high=WORKSPACE_HIGH,
                     tcp_quat=(0.0, 0.7071068, 0.7071068, 0.0))  # unit to 1e-7: accepted and normalised
    assert abs(np.linalg.norm(robot.tcp_quat) - 1.0) < 1e-15


def test_rgbd_camera_slot_exists():
    env = make("ZArmReach-v0", render_mode="rgb_array", camera_name="rgbd", width=64, height=48)
    env.reset(seed=0)
    assert env.render().shape == (48, 64, 3)


@pytest.mark.parametrize(("env_id", "required"), [("ZArmReach-v0", 0.98), ("ZArmPush-v0", 0.80),
                                                  ("ZArmPickAndPlace-v0", 0.90)])
def test_scripted_controller_solves_the_task(env_id, required):
    env = make(env_id)
    policy = policy_for(env_id)
    successes = 0
    for seed in range(100):
        obs, _ = env.reset(seed=seed)
        for _ in range(50):
            obs, _, _, _, info = env.step(policy(obs))
        successes += info["is_success"]
    assert successes / 100 >= required


# ---------------------------------------------------------------- MoveL convention
def test_movel_conversion_hand_examples():
    np.testing.assert_allclose(pose_to_movel([0.1, -0.2, 0.3], [1, 0, 0, 0]), [100, -200, 300, 0, 0, 0])
    s = np.sqrt(0.5)
    np.testing.assert_allclose(pose_to_movel([0, 0, 0], [s, 0, 0, s]), [0, 0, 0, 0, 0, 90], atol=1e-9)  # Rz(90)
    np.testing.assert_allclose(pose_to_movel([0, 0, 0], [s, s, 0, 0]), [0, 0, 0, 90, 0, 0], atol=1e-9)  # Rx(90)
    np.testing.assert_allclose(pose_to_movel([0, 0, 0], [s, 0, s, 0]), [0, 0, 0, 0, 90, 0], atol=1e-9)  # Ry(90)
    # R = Rz(90) Ry(0) Rx(180): tool down, as the twin's TCP
    np.testing.assert_allclose(pose_to_movel([0, 0, 0], [0, s, s, 0]), [0, 0, 0, 180, 0, 90], atol=1e-9)
    # Order matters: Rz(30) Ry(20) Rx(10) applied to x is Rz(30) Ry(20) x
    r = zyx_deg_to_matrix(10, 20, 30)
    c, s2 = np.cos(np.radians(20)), np.sin(np.radians(20))
    np.testing.assert_allclose(r[:, 0], [c * np.cos(np.radians(30)), c * np.sin(np.radians(30)), -s2], atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    xyz=st.lists(st.floats(-1000, 1000), min_size=3, max_size=3),
    rx=st.floats(-179.9, 179.9), ry=st.floats(-89.0, 89.0), rz=st.floats(-179.9, 179.9),
)
def test_movel_conversion_round_trips(xyz, rx, ry, rz):
    movel = np.array([*xyz, rx, ry, rz])
    position, quat = movel_to_pose(movel)
    np.testing.assert_allclose(pose_to_movel(position, quat), movel, atol=1e-6)


def test_movel_conversion_rejects_bad_input():
    with pytest.raises(ValueError, match="quat_wxyz"):
        pose_to_movel([0, 0, 0], [0, 0, 0, 0])
    with pytest.raises(ValueError, match="movel"):
        movel_to_pose([0, 0, 0, np.nan, 0, 0])


def test_real_time_mode_holds_the_rated_joint_speeds():
    env = make("ZArmPush-v0", real_time=True)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    ratios = []
    for _ in range(200):
        *_, info = env.step(rng.uniform(-1, 1, 4))
        ratios.append(info["joint_speed_ratio"])
    assert max(ratios) <= 1.0 + 1e-6
    default = make("ZArmPush-v0")
    default.reset(seed=0)
    *_, info = default.step(np.array([1.0, 1.0, 0.0, 0.0]))
    assert info["joint_speed_ratio"] > 1.0  # a full 5 cm step outruns the arm here; MoveL semantics reach it


def test_camera_file_places_the_rgbd_camera(tmp_path):
    """A camera description file (what `zarm-calibrate fit` writes as twin_camera.json) places `rgbd`."""
    # Camera 0.9 m from the task centre, looking at it (OpenCV optical frame: z forward, y down).
    eye, centre = np.array([-0.30, -0.85, 0.45]), np.array([-0.30, 0.0, 0.0])
    z = (centre - eye) / np.linalg.norm(centre - eye)
    x = np.cross(z, [0, 0, 1.0])
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = np.column_stack([x, np.cross(z, x), z]), eye
    K = [[600.0, 0, 330.5], [0, 600.0, 236.0], [0, 0, 1]]
    path = CameraDescription.from_opencv(T, np.array(K), 640, 480).save(tmp_path / "twin_camera.json")
    env = make("ZArmReach-v0", camera=str(path), render_mode="rgb_array", camera_name="rgbd",
               width=640, height=480)
    env.reset(seed=0)
    m, d = env.unwrapped.model, env.unwrapped.data
    cam = m.camera("rgbd").id
    np.testing.assert_allclose(d.cam_xpos[cam], eye, atol=1e-9)
    R_cv = d.cam_xmat[cam].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
    np.testing.assert_allclose(R_cv, T[:3, :3], atol=1e-9)
    # The goal marker's projection through K lands on the rendered marker.
    goal = env.unwrapped.goal
    p = T[:3, :3].T @ (goal - eye)
    u, v = K[0][0] * p[0] / p[2] + K[0][2], K[1][1] * p[1] / p[2] + K[1][2]
    image = env.render().astype(float)
    red = (image[..., 0] > 150) & (image[..., 1] < 80) & (image[..., 2] < 80)
    assert red.any(), "goal marker not visible"
    rows, cols = np.nonzero(red)
    assert abs(cols.mean() - u) < 3 and abs(rows.mean() - v) < 3, (cols.mean(), rows.mean(), u, v)
