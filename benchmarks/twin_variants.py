"""An experimental variant of the S622 twin with softer arm servos, for `--env twin_variants:ID` (run by hand).

    PYTHONPATH=benchmarks python benchmarks/trainer_curves.py --envs twin_variants:ZArmPickAndPlaceSoftServo-v0 ...
    python benchmarks/twin_variants.py      # 5 cm step tracking of the twin and of this variant

Not a product env. `benchmarks/grasp_basin.py` found that the twin loses a grasped cube in about half of the
off-centre grasps when it lifts at full speed (5 cm per 40 ms step), where the Fetch-equivalent env holds it.
The twin's stiff servos track each step's joint ramp, which starts and stops within the step, so the TCP sees
accelerations of 100-300 m/s^2 at every step, sideways too (along the fingers' closing axis) through the
wrist; the finger on the trailing side unloads and the cube slides or pivots out. Softer servos act like
Fetch's mocap weld: the arm lags behind a sharp step and the cube rides through it.

This variant changes two things and nothing else (the IK, tasks, observation and spaces are the twin's):
- every arm servo's kp is scaled by `KP_SCALE` and every kv by `KV_SCALE`;
- the joint set-point moves every physics substep (2 ms) along the step's ramp, rather than every servo
  period (4 ms); the last substep still holds the target at zero velocity.
It exists to test whether the grasp is what holds back learning on the twin's PickAndPlace; it tracks less
tightly (the README gives its tracking and grasp figures), so it is no replacement for the twin.
"""

from __future__ import annotations

import gymnasium as gym
import mujoco
import numpy as np

from zarm_envs import MAX_EPISODE_STEPS
from zarm_envs.envs.zarm import ZArmEnv
from zarm_envs.robots.zarm_s622 import ARM, ZArmS622

KP_SCALE = 0.25
KV_SCALE = 0.5


class SoftServoS622(ZArmS622):
    """The twin's robot with a set-point per substep (the servo gains are scaled by `soften`)."""

    def simulate(self, model: mujoco.MjModel, data: mujoco.MjData, n_substeps: int) -> None:
        """Stream this step's joint target as a linear ramp, one set-point per physics substep."""
        position, velocity = data.ctrl[self._position_ctrl], data.ctrl[self._velocity_ctrl]
        q0, q1 = self._q_start_of_step, position.copy()
        joint_step = q1 - q0
        ramp_velocity = joint_step / (n_substeps * model.opt.timestep)
        for i in range(1, n_substeps + 1):
            position[:] = q0 + (i / n_substeps) * joint_step
            velocity[:] = ramp_velocity if i < n_substeps else 0.0
            mujoco.mj_step(model, data)
        self._q_start_of_step = q1
        self._last_joint_step = joint_step


def soften(model: mujoco.MjModel, kp_scale: float = KP_SCALE, kv_scale: float = KV_SCALE) -> None:
    """Scale the arm's position (kp) and velocity (kv) servo gains in place."""
    for i in range(1, 7):
        position = model.actuator(f"{ARM}/actuator{i}").id
        model.actuator_gainprm[position, 0] *= kp_scale
        model.actuator_biasprm[position, 1] *= kp_scale
        velocity = model.actuator(f"{ARM}/velocity{i}").id
        model.actuator_gainprm[velocity, 0] *= kv_scale
        model.actuator_biasprm[velocity, 2] *= kv_scale


def soft_servo_env(task: str = "pick_and_place", **kwargs) -> ZArmEnv:
    """A `ZArmEnv` whose robot is `SoftServoS622`, with softened gains; keywords as `ZArmEnv`."""
    env = ZArmEnv(task, **kwargs)
    env.robot.__class__ = SoftServoS622
    soften(env.model)
    env.reset(seed=0)  # settle once with the new gains (every reset settles again)
    return env


for _name, _task in (("Reach", "reach"), ("Push", "push"), ("PickAndPlace", "pick_and_place")):
    _id = f"ZArm{_name}SoftServo-v0"
    if _id not in gym.registry:
        gym.register(id=_id, entry_point=soft_servo_env, kwargs={"task": _task}, max_episode_steps=MAX_EPISODE_STEPS)


def compare_tracking(steps: int = 200) -> None:
    """Print the 5 cm step tracking of `benchmarks/zarm_tracking.py` for the twin and for this variant."""
    from zarm_tracking import step_tracking

    print(f"{steps} random 5 cm steps from rest, TCP error [mm] after one / two steps: median, p95, max")
    for env_id in ("ZArmReach-v0", "ZArmReachSoftServo-v0"):
        errors = step_tracking(steps, env_id)
        cells = [f"{np.median(v):.2f}, {np.percentile(v, 95):.2f}, {v.max():.2f}" for v in
                 (errors["one_step"], errors["two_steps"])]
        print(f"  {env_id:24s} one step {cells[0]}   two steps {cells[1]}")


if __name__ == "__main__":
    compare_tracking()
