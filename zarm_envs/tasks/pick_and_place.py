"""PickAndPlace: grasp the cube and bring it to a goal on the table or up to 0.45 m above it."""

from zarm_envs.tasks.object_task import ObjectTask


class PickAndPlaceTask(ObjectTask):
    """Half of the goals are lifted by U(0, 0.45) m; achieved goal = cube position; gripper in use."""

    uses_gripper = True
    air_probability = 0.5
