"""The carrying readout (zarm_envs.trainer.readouts, used by benchmarks.trainer.priority_focus): held aloft,
lost after that, actions while held."""

import numpy as np

from zarm_envs.trainer.readouts import carrying


def _episode(grip_z: list[float], cube_z: list[float], cube_x: list[float] | None = None) -> dict:
    """Observations with the grip at x = 0 and the cube at (cube_x, 0, cube_z); actions numbered by step."""
    obs = np.zeros((len(grip_z), 25))
    obs[:, 2], obs[:, 5] = grip_z, cube_z
    if cube_x is not None:
        obs[:, 3] = cube_x
    actions = np.zeros((len(grip_z) - 1, 4))
    actions[:, 0] = np.arange(len(grip_z) - 1) / 10
    return {"obs": obs, "actions": actions}


def test_an_object_that_stays_on_the_table_is_never_carried():
    carried, lost, actions = carrying(_episode([0.1, 0.03, 0.03], [0.025, 0.025, 0.025]))
    assert not carried and not lost and len(actions) == 0


def test_held_aloft_then_carried_on_is_not_lost_and_returns_the_held_steps_actions():
    carried, lost, actions = carrying(_episode([0.03, 0.06, 0.09, 0.10], [0.025, 0.055, 0.085, 0.095]))
    assert carried and not lost
    np.testing.assert_allclose(actions[:, 0], [0.1, 0.2])  # steps 1 and 2 are held aloft (the last has no action)


def test_an_object_that_leaves_the_gripper_after_being_lifted_is_lost():
    carried, lost, _ = carrying(_episode([0.03, 0.08, 0.12], [0.025, 0.075, 0.025], [0.0, 0.0, 0.05]))
    assert carried and lost
