"""The Robot and Task interfaces, and the goal env that combines them (Robot x Task x Scene)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium.utils import EzPickle

from zarm_envs.errors import InvalidActionError, InvalidOptionError, SimulationUnstableError
from zarm_envs.observation import ObservationBuilder, Part, sensor, sensors
from zarm_envs.rendering import RENDER_MODES, RenderSettings, SceneRenderer
from zarm_envs.scene import TabletopScene

ACTION_SCALE = 0.05
"""Metres of commanded gripper displacement per unit of action (the anchor's value)."""

_STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION

OBSERVATION_BOUND = 100.0
"""Finite bound of every observation entry (the anchor uses inf, which Gymnasium's checker flags).

Entries are positions [m], angles [rad] or per-step displacements; none leaves +-100 in a sane simulation.
"""


@dataclass(frozen=True)
class GripperSensors:
    """Names of the sensors through which a robot reports its gripper (see assets/*/ *.xml)."""

    grip_pos: str
    grip_linvel: str
    finger_pos: tuple[str, str]
    finger_vel: tuple[str, str]


GRIP_POS, GRIPPER_STATE, GRIP_VELP, GRIPPER_VEL = "grip_pos", "gripper_state", "grip_velp", "gripper_vel"
"""Names of the observation parts every robot declares (Fetch's names), for tasks to order and refer to."""


class Robot(ABC):
    """A robot that moves its gripper by Cartesian displacements and opens or closes it."""

    sensors: GripperSensors
    workspace_low: np.ndarray
    workspace_high: np.ndarray
    """The box [m, world] the gripper target is clipped to; reset goals must lie inside it."""

    @abstractmethod
    def attach(self, scene: TabletopScene, block_gripper: bool) -> None:
        """Add the robot's MJCF to the scene; a blocked gripper stays shut whatever the action."""

    @abstractmethod
    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Resolve names to ids in the compiled model."""

    @abstractmethod
    def go_to_start(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Drive the robot to its start pose by simulating; the env stores the settled state."""

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Called after the settled start state has been restored."""

    @abstractmethod
    def step(
        self, model: mujoco.MjModel, data: mujoco.MjData, displacement: np.ndarray, gripper: float, n_substeps: int
    ) -> None:
        """One control step: command a gripper displacement [m, world] and a gripper command in [-1 close,
        1 open], and advance the physics by `n_substeps` (a robot may stream set-points within it)."""

    def info(self, data: mujoco.MjData) -> dict[str, Any]:
        """Robot-specific entries of the step's `info` (none by default)."""
        return {}

    def observation_parts(self) -> dict[str, Part]:
        """The robot's observation parts: grip position [m], finger positions [m], and their velocities
        (multiplied by dt: displacements per step)."""
        s = self.sensors
        return {
            GRIP_POS: sensor(s.grip_pos, 3),
            GRIPPER_STATE: sensors(s.finger_pos, 1),
            GRIP_VELP: sensor(s.grip_linvel, 3, per_step=True),
            GRIPPER_VEL: sensors(s.finger_vel, 1, per_step=True),
        }


class Task(ABC):
    """A goal task: its scene objects, start and goal sampling, achieved goal, reward and success."""

    uses_gripper: bool
    reward_type: str
    distance_threshold: float = 0.05
    observation_order: tuple[str, ...] = (GRIP_POS, GRIPPER_STATE, GRIP_VELP, GRIPPER_VEL)
    """The observation's parts in order: the robot's (see `Robot.observation_parts`) and the task's."""
    achieved_goal_part: str = GRIP_POS
    """The observation part that is the achieved goal."""

    def __init__(self, reward_type: str = "sparse", distance_threshold: float = 0.05) -> None:
        if reward_type not in ("sparse", "dense"):
            raise ValueError(f"reward_type must be 'sparse' or 'dense', got {reward_type!r}")
        self.reward_type = reward_type
        self.distance_threshold = distance_threshold

    @abstractmethod
    def attach(self, scene: TabletopScene) -> None:
        """Add the task's objects and its goal marker to the scene."""

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Resolve names to ids in the compiled model."""

    def after_settle(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Record what the settled start state defines (e.g. the object's resting height)."""

    @abstractmethod
    def reset(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        np_random: np.random.Generator,
        start_grip_pos: np.ndarray,
        workspace: tuple[np.ndarray, np.ndarray],
        options: dict[str, Any],
    ) -> np.ndarray:
        """Place the objects and return the goal; `options` overrides the sampled values."""

    @property
    def option_keys(self) -> frozenset[str]:
        """The `reset(options=...)` keys this task accepts."""
        return frozenset({"goal"})

    def observation_parts(self) -> dict[str, Part]:
        """The task's own observation parts (none by default)."""
        return {}

    @staticmethod
    def goal_distance(achieved_goal: np.ndarray, desired_goal: np.ndarray) -> np.ndarray:
        """Euclidean distance [m] over the last axis, for any leading batch shape."""
        return np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)

    def reward_from_distance(self, d: np.ndarray) -> np.ndarray:
        """Sparse -(d > threshold) as float32, or dense -d."""
        if self.reward_type == "sparse":
            return -(d > self.distance_threshold).astype(np.float32)
        return -d

    def success_from_distance(self, d: np.ndarray) -> np.ndarray:
        """1.0 where the goal is reached (d < threshold), as float32."""
        return (d < self.distance_threshold).astype(np.float32)

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> np.ndarray:
        """Reward over any leading batch shape (Gymnasium-Robotics convention; `info` is ignored)."""
        return self.reward_from_distance(self.goal_distance(achieved_goal, desired_goal))

    def is_success(self, achieved_goal: np.ndarray, desired_goal: np.ndarray) -> np.ndarray:
        """Success flag over any leading batch shape."""
        return self.success_from_distance(self.goal_distance(achieved_goal, desired_goal))


class RobotTaskEnv(gym.Env, EzPickle):
    """A Gymnasium-Robotics goal env made of a Robot, a Task and a TabletopScene.

    The observation (`observation` key) lists the robot's and the task's declared parts in the task's
    `observation_order` (the Fetch layout for our tasks; docs/envs.md gives each slice). Positions and
    velocities are read from sensors computed at the start of the last physics substep (as the anchor's
    PickAndPlace does); velocities are multiplied by the control step dt.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": list(RENDER_MODES), "render_fps": 25}

    def __init__(
        self, robot: Robot, task: Task, scene: TabletopScene, n_substeps: int = 20,
        render: RenderSettings = RenderSettings(),  # noqa: B008  (frozen dataclass: a shared default is safe)
    ) -> None:
        self.robot, self.task, self.scene = robot, task, scene
        self.n_substeps = n_substeps
        self.render_mode = render.render_mode

        robot.attach(scene, block_gripper=not task.uses_gripper)
        task.attach(scene)
        scene.add_default_cameras()
        self.model = scene.compile()
        self.data = mujoco.MjData(self.model)
        self.dt = self.model.opt.timestep * n_substeps
        robot.bind(self.model, self.data)
        task.bind(self.model, self.data)

        robot.go_to_start(self.model, self.data)
        mujoco.mj_forward(self.model, self.data)
        task.after_settle(self.model, self.data)
        self._check_warnings("while settling the start state")
        self._start_state = np.empty(mujoco.mj_stateSize(self.model, _STATE_SPEC))
        mujoco.mj_getState(self.model, self.data, self._start_state, _STATE_SPEC)
        self._observe = ObservationBuilder(
            self.model, {**robot.observation_parts(), **task.observation_parts()}, task.observation_order, self.dt
        )
        self._goal_slice = self._observe.slices[task.achieved_goal_part]
        self.initial_gripper_xpos = self._observe(self.data)[self._observe.slices[GRIP_POS]].copy()
        self.goal = np.zeros(3)

        n_obs, bound = self._observe.size, OBSERVATION_BOUND
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self.observation_space = gym.spaces.Dict(
            {
                "observation": gym.spaces.Box(-bound, bound, shape=(n_obs,), dtype=np.float64),
                "achieved_goal": gym.spaces.Box(-bound, bound, shape=(3,), dtype=np.float64),
                "desired_goal": gym.spaces.Box(-bound, bound, shape=(3,), dtype=np.float64),
            }
        )
        self._renderer = SceneRenderer(self.model, self.data, render)

    # ----------------------------------------------------------------- Gymnasium API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = set(options) - self.task.option_keys
        if unknown:
            raise InvalidOptionError(
                f"unknown reset option(s) {sorted(unknown)}; this task accepts {sorted(self.task.option_keys)}"
            )
        mujoco.mj_resetData(self.model, self.data)
        mujoco.mj_setState(self.model, self.data, self._start_state, _STATE_SPEC)
        self.robot.reset(self.model, self.data)
        workspace = (self.robot.workspace_low, self.robot.workspace_high)
        goal = self.task.reset(self.model, self.data, self.np_random, self.initial_gripper_xpos, workspace, options)
        self.goal = np.asarray(goal, dtype=np.float64).copy()
        mujoco.mj_forward(self.model, self.data)
        if self.render_mode == "human":
            self.render()
        return self._observation(), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (4,):
            raise InvalidActionError(f"action must have shape (4,), got shape {a.shape}: {a!r}")
        if not np.isfinite(a).all():
            raise InvalidActionError(f"action must be finite, got {a!r}")
        a = a.clip(-1.0, 1.0)
        self._physics_step(a[:3] * ACTION_SCALE, a[3])
        obs = self._observation()
        distance = self.task.goal_distance(obs["achieved_goal"], self.goal)  # once for success and reward
        info = {"is_success": self.task.success_from_distance(distance)}
        info.update(self.robot.info(self.data))
        reward = self.task.reward_from_distance(distance)
        if self.render_mode == "human":
            self.render()
        return obs, reward, False, False, info

    def render(self):
        return self._renderer.render()

    def close(self) -> None:
        self._renderer.close()

    # ----------------------------------------------------------------- goal-env API
    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """Batched reward (Gymnasium-Robotics convention; `info` is ignored)."""
        return self.task.compute_reward(achieved_goal, desired_goal, info)

    def compute_terminated(self, achieved_goal, desired_goal, info=None) -> bool:
        """Never terminates, as the anchor (episodes end by the 50-step time limit)."""
        return False

    def compute_truncated(self, achieved_goal, desired_goal, info=None) -> bool:
        """Truncation is left to the TimeLimit wrapper."""
        return False

    # ----------------------------------------------------------------- internals
    def _physics_step(self, displacement: np.ndarray, gripper: float) -> None:
        self.robot.step(self.model, self.data, displacement, gripper, self.n_substeps)
        if self.data.warning.number.any():
            self._check_warnings("during a step")

    def _check_warnings(self, when: str) -> None:
        counts = self.data.warning.number
        if counts.any():
            names = [mujoco.mjtWarning(i).name for i in np.flatnonzero(counts)]
            raise SimulationUnstableError(
                f"MuJoCo warned {names} {when} at t = {self.data.time:.3f} s; the simulation is not trustworthy "
                "(call reset())"
            )

    def _observation(self) -> dict[str, np.ndarray]:
        obs = self._observe(self.data)
        return {
            "observation": obs,
            "achieved_goal": obs[self._goal_slice].copy(),
            "desired_goal": self.goal.copy(),
        }

    # ----------------------------------------------------------------- pickling
    # A pickled env is rebuilt from its constructor arguments (concrete envs call EzPickle.__init__),
    # then its whole MjData (derived quantities included), goal marker, goal and random generator are
    # restored, so the copy continues exactly as the original would.
    def __getstate__(self) -> dict[str, Any]:
        state = EzPickle.__getstate__(self)
        rng = self._np_random.bit_generator.state if self._np_random is not None else None
        state.update(data=self.data, goal=self.goal.copy(), rng_state=rng, body_pos=self.model.body_pos.copy())
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        EzPickle.__setstate__(self, state)
        mujoco.mj_copyData(self.data, self.model, state["data"])
        self.model.body_pos[:] = state["body_pos"]
        self.goal = state["goal"]
        if state["rng_state"] is not None:
            self._np_random = np.random.Generator(np.random.PCG64())
            self._np_random.bit_generator.state = state["rng_state"]
