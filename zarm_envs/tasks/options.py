"""Validation of `reset(options=...)` values."""

from __future__ import annotations

import numpy as np

from zarm_envs.errors import InvalidOptionError


def check_point(name: str, value, low: np.ndarray, high: np.ndarray, what: str) -> np.ndarray:
    """`value` as a float array inside [low, high], or an InvalidOptionError saying the allowed range."""
    point = np.asarray(value, dtype=np.float64)
    if point.shape != low.shape:
        raise InvalidOptionError(f"reset option {name!r} must have {low.size} values, got {value!r}")
    if not np.isfinite(point).all() or (point < low).any() or (point > high).any():
        raise InvalidOptionError(
            f"reset option {name!r} = {point.tolist()} is outside {what}: "
            f"allowed range {np.round(low, 4).tolist()} .. {np.round(high, 4).tolist()}"
        )
    return point
