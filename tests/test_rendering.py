"""Headless rendering (MUJOCO_GL=egl): RGB frames, metric depth, camera choice."""

import numpy as np
import pytest

from tests.conftest import make


@pytest.fixture(scope="module")
def rgb_env():
    env = make("zarm_envs/FetchPickAndPlace-v0", render_mode="rgb_array", width=160, height=120)
    env.reset(seed=0)
    yield env
    env.close()


def test_rgb_frame(rgb_env):
    frame = rgb_env.render()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # not a blank image


def test_depth_is_metric_from_the_top_camera():
    env = make("zarm_envs/FetchPush-v0", render_mode="depth_array", width=64, height=64, camera_name="top")
    env.reset(seed=0)
    depth = env.render()
    assert depth.shape == (64, 64) and depth.dtype == np.float32
    # The top camera is 1.6 m above the table top, looking straight down at its centre.
    assert depth[32, 32] == pytest.approx(1.6, abs=0.02)
    env.close()


def test_camera_choice_changes_the_view():
    frames = []
    for camera in ("overview", "front", "side", "top"):
        env = make("zarm_envs/FetchReach-v0", render_mode="rgb_array", width=64, height=64, camera_name=camera)
        env.reset(seed=0)
        frames.append(env.render().astype(float))
        env.close()
    for i in range(len(frames)):
        for j in range(i + 1, len(frames)):
            assert np.abs(frames[i] - frames[j]).mean() > 1.0


def test_goal_marker_moves_with_the_goal(rgb_env):
    inner = rgb_env.unwrapped
    obs, _ = rgb_env.reset(seed=3)
    np.testing.assert_allclose(inner.data.site("goal").xpos, obs["desired_goal"], atol=1e-12)


def test_human_mode_without_a_display_says_so(monkeypatch):
    from zarm_envs.errors import RenderError

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    env = make("zarm_envs/FetchReach-v0", render_mode="human")
    with pytest.raises(RenderError, match="needs a display"):
        env.reset(seed=0)
