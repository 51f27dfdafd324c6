import os

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np
import pytest

from calibration.targets import AprilTagTarget, CharucoTarget

TAG = AprilTagTarget("tag36h11", 0, 0.08)
BOARD = CharucoTarget((5, 4), 0.04, 0.03, "DICT_4X4_50")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
