"""Push: slide the cube to a goal on the table with the gripper held shut."""

from zarm_envs.tasks.object_task import ObjectTask


class PushTask(ObjectTask):
    """Goal on the table at the cube's resting height; achieved goal = cube position; gripper blocked."""

    uses_gripper = False
    air_probability = 0.0
