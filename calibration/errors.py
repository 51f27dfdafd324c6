"""Exceptions of the calibration package: one root, specific subclasses with messages that name the problem."""

from __future__ import annotations


class CalibrationError(Exception):
    """Root of every error raised by the calibration package."""


class DatasetError(CalibrationError, ValueError):
    """An input file is missing, unreadable or malformed; the message names the file and the bad value."""


class TargetError(CalibrationError, ValueError):
    """A target description is invalid (unknown type, family or dictionary, bad sizes)."""


class DegenerateDataError(CalibrationError):
    """The views cannot determine the transforms (too few usable views, no rotation diversity)."""


class SolverError(CalibrationError):
    """The solver failed to produce a finite solution."""
