"""Rendering for the goal envs: headless RGB and metric depth through `mujoco.Renderer`, or a viewer."""

from __future__ import annotations

import os
from dataclasses import dataclass

import mujoco
import numpy as np

from zarm_envs.errors import RenderError

RENDER_MODES = ("human", "rgb_array", "depth_array")


@dataclass(frozen=True)
class RenderSettings:
    """How an env renders.

    Attributes:
        render_mode: None, "rgb_array", "depth_array" or "human".
        width, height: image size [px] for the array render modes.
        camera_name: a scene camera ("overview" by default), or
        camera_id: a camera index (-1 is MuJoCo's free camera).
    """

    render_mode: str | None = None
    width: int = 480
    height: int = 480
    camera_name: str | None = None
    camera_id: int | None = None

    def __post_init__(self) -> None:
        if self.render_mode is not None and self.render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode must be one of {list(RENDER_MODES)}, got {self.render_mode!r}")
        if self.camera_name is not None and self.camera_id is not None:
            raise ValueError("give camera_name or camera_id, not both")


class SceneRenderer:
    """Renders one model's data from a named camera, created lazily on the first frame.

    `rgb_array` frames are (height, width, 3) uint8; `depth_array` frames are (height, width)
    float32 distances along the optical axis in metres; `human` opens `mujoco.viewer` (needs a display).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, settings: RenderSettings) -> None:
        render_mode, camera_name, camera_id = settings.render_mode, settings.camera_name, settings.camera_id
        self.model, self.data, self.render_mode = model, data, render_mode
        self.width, self.height = int(settings.width), int(settings.height)
        names = [model.camera(i).name for i in range(model.ncam)]
        if camera_name is None and camera_id is None:
            camera_name = "overview" if "overview" in names else None
        if camera_name is not None:
            if camera_name not in names:
                raise ValueError(f"unknown camera_name {camera_name!r}; available cameras: {names}")
            camera_id = names.index(camera_name)
        elif camera_id is not None and not -1 <= camera_id < model.ncam:
            raise ValueError(f"camera_id must be -1 (free camera) or in 0..{model.ncam - 1}, got {camera_id}")
        self.camera_id = -1 if camera_id is None else int(camera_id)
        if render_mode in ("rgb_array", "depth_array"):
            off_w, off_h = model.vis.global_.offwidth, model.vis.global_.offheight
            if self.width > off_w or self.height > off_h:
                raise ValueError(f"render size {self.width}x{self.height} exceeds the model's framebuffer {off_w}x{off_h}")
        self._renderer: mujoco.Renderer | None = None
        self._viewer = None

    def render(self) -> np.ndarray | None:
        """One frame in the env's render mode (None for `human` and for no render mode)."""
        if self.render_mode is None:
            return None
        if self.render_mode == "human":
            return self._render_human()
        if self._renderer is None:
            self._renderer = mujoco.Renderer(self.model, self.height, self.width)
            if self.render_mode == "depth_array":
                self._renderer.enable_depth_rendering()
        self._renderer.update_scene(self.data, camera=self.camera_id)
        frame = self._renderer.render()
        return frame.astype(np.float32, copy=False) if self.render_mode == "depth_array" else frame

    def _render_human(self) -> None:
        if self._viewer is None:
            if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
                raise RenderError("render_mode='human' needs a display; use 'rgb_array' or 'depth_array' headless")
            import mujoco.viewer

            self._viewer = mujoco.viewer.launch_passive(self.model, self.data)
            if self.camera_id >= 0:
                self._viewer.cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
                self._viewer.cam.fixedcamid = self.camera_id
        self._viewer.sync()

    def close(self) -> None:
        """Free the GL context and close the viewer window."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
