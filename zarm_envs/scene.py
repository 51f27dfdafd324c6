"""Scene composition with `dm_control.mjcf`: a tabletop arena, plus what robots and tasks attach."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from dm_control import mjcf

from zarm_envs._paths import asset_path


@dataclass(frozen=True)
class Table:
    """A static box table.

    Attributes:
        center: centre of the box in world coordinates [m].
        half_size: half extents of the box [m]; the top is at center z + half_size z.
        friction: the table's (sliding, torsional, rolling) friction; None keeps MuJoCo's default (1, 0.005,
            0.0001).
    """

    center: tuple[float, float, float]
    half_size: tuple[float, float, float]
    friction: tuple[float, float, float] | None = None

    @property
    def top_z(self) -> float:
        """Height of the table top [m]."""
        return self.center[2] + self.half_size[2]

    def xy_bounds(self, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper xy corners of the table top, shrunk by `margin` [m]."""
        c = np.asarray(self.center[:2])
        h = np.asarray(self.half_size[:2]) - margin
        return c - h, c + h


def look_at_xyaxes(pos: np.ndarray, target: np.ndarray) -> list[float]:
    """MJCF `xyaxes` of a camera at `pos` looking at `target` with the world z axis up."""
    forward = np.asarray(target, float) - np.asarray(pos, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    if np.linalg.norm(right) < 1e-9:  # looking straight down: keep image x along world x
        right = np.array([1.0, 0.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    return [*right.tolist(), *up.tolist()]


def orbit_position(lookat: np.ndarray, distance: float, azimuth_deg: float, elevation_deg: float) -> np.ndarray:
    """Camera position of MuJoCo's free-camera parametrisation (distance, azimuth, elevation)."""
    az, el = math.radians(azimuth_deg), math.radians(elevation_deg)
    offset = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    return np.asarray(lookat, float) - distance * offset


class TabletopScene:
    """The arena every task shares: floor, light, a table, cameras; robots and objects attach to it."""

    def __init__(self, table: Table) -> None:
        self.table = table
        self.root = mjcf.from_path(str(asset_path("scenes/tabletop.xml")))
        self.root.find("body", "table").pos = table.center
        self.root.find("geom", "table_top").size = table.half_size
        if table.friction is not None:
            self.root.find("geom", "table_top").friction = table.friction
        self.root.find("geom", "floor").pos = (0.0, 0.0, table.center[2] - table.half_size[2])

    def attach(
        self,
        child: mjcf.RootElement,
        pos: tuple[float, float, float] = (0.0, 0.0, 0.0),
        free_joint: str | None = None,
        free_joint_damping: float = 0.0,
    ) -> mjcf.Element:
        """Attach a model at `pos`; with `free_joint` it gets a free joint. Returns the attachment frame.

        The compiled joint is named `frame_joint_name(child, free_joint)`.
        """
        frame = self.root.worldbody.attach(child)
        frame.pos = pos
        if free_joint is not None:
            frame.add("joint", name=free_joint, type="free", damping=free_joint_damping)
        return frame

    @staticmethod
    def frame_joint_name(child: mjcf.RootElement, joint: str) -> str:
        """Compiled name of a joint added to the attachment frame of `child`."""
        return f"{child.model}/{joint}/"

    def add_camera(self, name: str, pos: np.ndarray, target: np.ndarray, fovy: float = 45.0) -> None:
        """A fixed camera at `pos` looking at `target` [m, world]."""
        self.root.worldbody.add(
            "camera", name=name, pos=np.asarray(pos).tolist(), xyaxes=look_at_xyaxes(pos, target), fovy=fovy
        )

    def add_default_cameras(self) -> None:
        """Cameras around the table: `overview` (the anchor's default view), `front`, `side`, `top`."""
        top = np.array([*self.table.center[:2], self.table.top_z])
        lookat = top + [0.0, 0.0, 0.15]
        self.add_camera("overview", orbit_position(lookat, 2.5, 132.0, -14.0), lookat)
        self.add_camera("front", lookat + [1.4, 0.0, 0.5], lookat)
        self.add_camera("side", lookat + [0.0, -0.9, 0.3], lookat)
        self.add_camera("top", top + [0.0, 0.0, 1.6], top)

    def compile(self) -> mujoco.MjModel:
        """Compile the composed MJCF to a MuJoCo model."""
        return mujoco.MjModel.from_xml_string(self.root.to_xml_string(), self.root.get_assets())
