"""Ground-truth calibration datasets rendered from the Z-Arm S622 twin.

Scene (dm_control.mjcf): the robot-only MJCF at the world origin (world = base frame), a thin slab on
`attachment_site` whose front face carries the target image (mesh with explicit texture coordinates), and a
fixed camera placed by `zarm_envs.twin.CameraDescription` from a T_base_camera and intrinsics. Flange poses follow
the view plan of `calibration.simulate` (default "grid": five image positions x depths 0.7 / 0.9 / 1.1 m,
tilted 30-45 deg in every direction; or "random") and are reached by numerical IK on the twin; views that are
unreachable, below the table or not fully detected (occluded by the arm) are redrawn.
Renders (MUJOCO_GL=egl) are noise-free; `noise_px` warps each image by a random smooth displacement field of
that standard deviation per axis [px] (so each corner moves by about that much) and adds grey-level noise.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import NamedTuple

os.environ.setdefault("MUJOCO_GL", "egl")

import cv2
import mujoco
import numpy as np
from dm_control import mjcf

from calibration.camera import CameraIntrinsics
from calibration.detection import Detector
from calibration.kinematics import solve_flange_ik
from calibration.simulate import PLAN_SHRINK, planned_target_pose, random_mounts, random_target_pose
from calibration.targets import Target
from calibration.transforms import invert, make_T, transform_points
from zarm_envs.atomic_write import write_text_atomic
from zarm_envs.rotations import matrix_to_quat_wxyz
from zarm_envs.twin import FLANGE_SITE, JOINT_NAMES, CameraDescription, ForwardKinematics, robot_model_path
from zarm_envs.twin.camera import OPENCV_TO_MUJOCO

CAMERA_NAME = "calibration_camera"
TARGET_BODY = "target"
SLAB_THICKNESS_M = 0.002


def target_model(target: Target, T_flange_target: np.ndarray, texture_px: int = 1024) -> mjcf.RootElement:
    """An MJCF model (model name "target") whose body `target` carries the textured target face at z = 0."""
    tex = target.texture()
    image = tex.image
    scale = texture_px / max(image.shape)
    if scale < 1:
        image = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    ok, png = cv2.imencode(".png", cv2.cvtColor(image, cv2.COLOR_GRAY2BGR))
    assert ok
    w, h, d = tex.width_m / 2, tex.height_m / 2, SLAB_THICKNESS_M
    # front face (z = 0, facing +z) then back face; texcoord (0, 0) is the image's top-left
    xy = np.array([[-w, -h], [w, -h], [w, h], [-w, h]])
    vertex = np.concatenate([np.c_[xy, np.zeros(4)], np.c_[xy, -d * np.ones(4)]])
    uv = np.c_[(xy[:, 0] + w) / (2 * w), (h - xy[:, 1]) / (2 * h)]
    texcoord = np.concatenate([uv, uv])
    face = [0, 1, 2, 0, 2, 3, 4, 6, 5, 4, 7, 6, 0, 4, 5, 0, 5, 1, 1, 5, 6, 1, 6, 2, 2, 6, 7, 2, 7, 3, 3, 7, 4, 3, 4, 0]
    model = mjcf.RootElement(model="target")
    model.asset.add("texture", name="target_tex", type="2d", file=mjcf.Asset(png.tobytes(), ".png"))
    model.asset.add("material", name="target_mat", texture="target_tex", specular=0.0, shininess=0.0,
                    emission=0.6, rgba=[1, 1, 1, 1])
    model.asset.add("mesh", name="target_slab", vertex=vertex.ravel().tolist(), face=face,
                    texcoord=texcoord.ravel().tolist())
    body = model.worldbody.add("body", name=TARGET_BODY, pos=T_flange_target[:3, 3].tolist(),
                               quat=matrix_to_quat_wxyz(T_flange_target[:3, :3]).tolist())
    body.add("geom", name="target_face", type="mesh", mesh="target_slab", material="target_mat",
             contype=0, conaffinity=0, mass=0.01)
    return model


def build_scene(target: Target, camera: CameraIntrinsics, T_base_camera: np.ndarray,
                T_flange_target: np.ndarray, arm: bool = True) -> mjcf.RootElement:
    """The calibration scene. With `arm=False` the target hangs on a mocap body `flange` instead of the arm."""
    root = mjcf.RootElement(model="calib")
    root.visual.__getattr__("global").offwidth = camera.width
    root.visual.__getattr__("global").offheight = camera.height
    root.visual.headlight.ambient = [0.4, 0.4, 0.4]
    root.visual.headlight.diffuse = [0.5, 0.5, 0.5]
    root.visual.headlight.specular = [0.0, 0.0, 0.0]
    root.visual.map.znear = 0.01
    root.asset.add("texture", name="sky", type="skybox", builtin="flat", rgb1=[0.45, 0.45, 0.45],
                   rgb2=[0.45, 0.45, 0.45], width=8, height=8)
    tmodel = target_model(target, T_flange_target)
    if arm:
        robot = mjcf.from_path(str(robot_model_path()))
        robot.find("site", FLANGE_SITE).attach(tmodel)
        root.worldbody.attach(robot)
    else:
        flange = root.worldbody.add("body", name="flange", mocap=True)
        flange.add("site", name=FLANGE_SITE, size=[0.002]).attach(tmodel)
    description = CameraDescription.from_opencv(T_base_camera, camera.K, camera.width, camera.height)
    root.worldbody.add("camera", name=CAMERA_NAME, **description.mjcf_attributes())
    return root


class TwinRenderer:
    """Compiled calibration scene with a renderer; renders the target for joint angles or a flange pose."""

    def __init__(self, root: mjcf.RootElement, camera: CameraIntrinsics) -> None:
        self.model = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
        self.data = mujoco.MjData(self.model)
        self.camera = camera
        self.renderer = mujoco.Renderer(self.model, camera.height, camera.width)
        names = [self.model.joint(i).name for i in range(self.model.njnt)]
        self.qpos_adr = [int(self.model.jnt_qposadr[names.index(n)]) for n in names if n.split("/")[-1] in JOINT_NAMES]
        self.site_id = next((i for i in range(self.model.nsite) if self.model.site(i).name.endswith(FLANGE_SITE)), -1)
        self.target_id = next(i for i in range(self.model.nbody) if self.model.body(i).name.endswith(TARGET_BODY))
        self.cam_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, CAMERA_NAME)
        mujoco.mj_kinematics(self.model, self.data)

    def set_joints(self, q: np.ndarray) -> None:
        """Put the arm at joint angles q [rad] and update kinematics."""
        self.data.qpos[self.qpos_adr] = q
        mujoco.mj_kinematics(self.model, self.data)

    def set_flange(self, T_base_flange: np.ndarray) -> None:
        """Put the mocap flange (scene without arm) at a pose and update kinematics."""
        self.data.mocap_pos[0] = T_base_flange[:3, 3]
        self.data.mocap_quat[0] = matrix_to_quat_wxyz(T_base_flange[:3, :3])
        mujoco.mj_kinematics(self.model, self.data)

    def render(self) -> np.ndarray:
        """(H, W, 3) uint8 RGB image from the calibration camera."""
        mujoco.mj_camlight(self.model, self.data)
        self.renderer.update_scene(self.data, camera=self.cam_id)
        return self.renderer.render().copy()

    def T_base_flange(self) -> np.ndarray:
        """Current flange pose (arm scenes: the attachment site)."""
        return make_T(self.data.site_xmat[self.site_id].reshape(3, 3), self.data.site_xpos[self.site_id])

    def T_base_target(self) -> np.ndarray:
        """Current pose of the target body (ground truth; not the re-oriented mesh geom)."""
        return make_T(self.data.xmat[self.target_id].reshape(3, 3), self.data.xpos[self.target_id])

    def T_base_camera(self) -> np.ndarray:
        """The compiled camera's pose, converted to the OpenCV optical frame."""
        mujoco.mj_comPos(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)
        R = self.data.cam_xmat[self.cam_id].reshape(3, 3) @ OPENCV_TO_MUJOCO
        return make_T(R, self.data.cam_xpos[self.cam_id])

    def close(self) -> None:
        self.renderer.close()


def displacement_noise(image: np.ndarray, sigma_px: float, rng: np.random.Generator,
                       correlation_px: float = 6.0, grey_sigma: float = 2.0) -> np.ndarray:
    """Warp an image by a smooth random displacement field (`sigma_px` per axis [px]) and add grey noise."""
    img = image.astype(np.float32)
    h, w = img.shape[:2]
    if sigma_px > 0:
        fields = []
        for _ in range(2):
            f = cv2.GaussianBlur(rng.normal(size=(h, w)).astype(np.float32), (0, 0), correlation_px)
            fields.append(f / f.std() * sigma_px)
        u, v = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
        img = cv2.remap(img, u + fields[0], v + fields[1], cv2.INTER_CUBIC, borderMode=cv2.BORDER_REPLICATE)
    if grey_sigma > 0:
        img = img + rng.normal(0.0, grey_sigma, img.shape)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


class SynthView(NamedTuple):
    """One rendered view: image (BGR uint8), joint angles [rad], flange pose (FK)."""

    image: np.ndarray
    q: np.ndarray
    T_base_flange: np.ndarray


def render_dataset(target: Target, camera: CameraIntrinsics, n_views: int, noise_px: float, seed: int,
                   distance_m: float = 0.9, plan: str = "grid") -> tuple[list[SynthView], np.ndarray, np.ndarray]:
    """Render `n_views` detectable views of the target on the twin.

    Args:
        plan: "grid": the documented view plan (`calibration.simulate.planned_target_pose`: five image
            positions x three depths, tilted 30-45 deg in every direction), each view retried (new jitter,
            then nearer the middle of the plan: `PLAN_SHRINK`) while it is unreachable, below the table
            (target corners under z = 2 cm) or not fully detected (occluded), then replaced by a random view; "random": every view drawn by
            `calibration.simulate.random_target_pose` (depth 0.7-1.1 m, tilt up to 45 deg), redrawn until
            usable.

    Returns:
        (views, T_base_camera, T_flange_target): the views and the true transforms (as compiled by MuJoCo).
    """
    if plan not in ("grid", "random"):
        raise ValueError(f"unknown view plan {plan!r}; available: grid, random")
    rng = np.random.default_rng(seed)
    T_base_camera, T_flange_target = random_mounts(rng, distance_m)
    twin = TwinRenderer(build_scene(target, camera, T_base_camera, T_flange_target), camera)
    fk = ForwardKinematics()
    detector = Detector(target, camera.K, camera.D)
    corners = target.object_points(np.arange(target.max_corners))
    phase = rng.uniform(0.0, 2 * np.pi) if plan == "grid" else 0.0  # "random" keeps the earlier draws

    def attempt(T_ct: np.ndarray, min_height_m: float | None) -> SynthView | None:
        if min_height_m is not None and transform_points(T_base_camera @ T_ct, corners)[:, 2].min() < min_height_m:
            return None
        q = solve_flange_ik(fk, T_base_camera @ T_ct @ invert(T_flange_target), rng, tol=1e-7)
        if q is None:
            return None
        twin.set_joints(q)
        rgb = twin.render()
        det = detector.detect(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))
        if not det.ok or len(det.ids) < target.max_corners:
            return None  # the arm hides part of the target
        noisy = displacement_noise(rgb, noise_px, rng)
        if not detector.detect(cv2.cvtColor(noisy, cv2.COLOR_RGB2GRAY)).ok:
            return None
        return SynthView(cv2.cvtColor(noisy, cv2.COLOR_RGB2BGR), q, twin.T_base_flange())

    def random_view() -> SynthView | None:
        return attempt(random_target_pose(rng, target, camera, (distance_m - 0.2, distance_m + 0.2), 45.0),
                       0.02 if plan == "grid" else None)

    views: list[SynthView] = []
    try:
        if plan == "grid":
            for k in range(n_views):
                view = None
                for shrink in np.repeat(PLAN_SHRINK, 2):  # two jitters per shrink factor (occlusion)
                    view = attempt(planned_target_pose(rng, k, n_views, target, camera, distance_m, shrink=shrink,
                                                       phase=phase), 0.02)
                    if view is not None:
                        break
                for _ in range(60):
                    if view is not None:
                        break
                    view = random_view()
                if view is not None:
                    views.append(view)
        else:
            for _ in range(60 * n_views):
                if len(views) == n_views:
                    break
                view = random_view()
                if view is not None:
                    views.append(view)
        if len(views) < n_views:
            raise RuntimeError(f"only {len(views)} of {n_views} views could be rendered with the target visible")
        T_base_target = twin.T_base_target()
        T_flange_target_true = invert(twin.T_base_flange()) @ T_base_target
        return views, twin.T_base_camera(), T_flange_target_true
    finally:
        twin.close()


DEFAULT_SYNTH_CAMERA = CameraIntrinsics(
    640, 480, np.array([[600.0, 0.0, 322.5], [0.0, 600.0, 236.5], [0.0, 0.0, 1.0]]), np.zeros(5))
"""640 x 480, f = 600 px, principal point slightly off centre, no distortion (MuJoCo renders none)."""


def default_target(kind: str) -> Target:
    """The targets `zarm-calibrate synth` renders: an 80 mm tag36h11 id 0, or a 5x4 ChArUco board of 40 mm
    squares, 30 mm DICT_4X4_50 markers (200 x 160 mm, 12 corners)."""
    from calibration.targets import AprilTagTarget, CharucoTarget

    if kind == "apriltag":
        return AprilTagTarget("tag36h11", 0, 0.08)
    if kind == "charuco":
        return CharucoTarget((5, 4), 0.04, 0.03, "DICT_4X4_50")
    raise ValueError(f"unknown target kind {kind!r}; available: apriltag, charuco")


def write_synthetic_dataset(out: str | Path, target_kind: str = "apriltag", n_views: int = 15,
                            noise_px: float = 0.5, seed: int = 0, joints_only: bool = False,
                            camera: CameraIntrinsics = DEFAULT_SYNTH_CAMERA, plan: str = "grid") -> dict:
    """Render a dataset folder in the input format, plus `truth.yaml` with the true transforms.

    Returns:
        The truth mapping (T_base_camera, T_flange_target as `transform_dict`s, and the settings).
    """
    import yaml

    from calibration.io import write_dataset_files, write_image
    from calibration.output import transform_dict

    out = Path(out)
    target = default_target(target_kind)
    views, T_base_camera, T_flange_target = render_dataset(target, camera, n_views, noise_px, seed, plan=plan)
    (out / "images").mkdir(parents=True, exist_ok=True)
    rows = []
    for i, v in enumerate(views):
        name = f"images/view_{i:02d}.png"
        write_image(out / name, v.image)
        rows.append({"image": name, "T_base_flange": None if joints_only else v.T_base_flange, "q": v.q})
    write_dataset_files(out, camera, target, rows)
    truth = {"T_base_camera": transform_dict(T_base_camera), "T_flange_target": transform_dict(T_flange_target),
             "seed": seed, "views": n_views, "noise_px": noise_px, "plan": plan, "target": target.to_dict(),
             "note": "true transforms of the rendered scene (T_base_camera: the compiled MuJoCo camera converted "
                     "to the OpenCV optical frame; T_flange_target: target body in the attachment_site frame)"}
    write_text_atomic(out / "truth.yaml", yaml.safe_dump(truth, sort_keys=False, default_flow_style=None))
    return truth
