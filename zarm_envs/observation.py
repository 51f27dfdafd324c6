"""Observation parts that robots and tasks declare, and the builder that composes them into one vector.

A robot declares its parts (grip position, finger positions, velocities), a task its own (object position,
object relative to the grip, orientation, ...) and the order in which the observation lists them; the env
compiles them once into a gather plan over `data.sensordata` and fills the vector on every step with one
gather, the differences, the orientations and one multiplication by dt. A new task declares new parts and
needs no edit to the env.

Part kinds:
- `SensorPart`: sensor values, read as they are;
- `DifferencePart`: one part minus another (e.g. object minus grip position);
- `SiteEulerPart`: a site's orientation as Euler angles (the Fetch observation's convention).
Parts marked `per_step` are multiplied by the control step dt after the differences are taken (Fetch's
velocity entries are displacements per step).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from zarm_envs.rotations import euler_xyz_from_matrix


@dataclass(frozen=True)
class SensorPart:
    """The values of one or more sensors, concatenated (e.g. the two finger positions)."""

    sensors: tuple[str, ...]
    dims: tuple[int, ...]
    per_step: bool = False

    @property
    def size(self) -> int:
        return sum(self.dims)


@dataclass(frozen=True)
class DifferencePart:
    """`minuend - subtrahend`, two sensor parts of the same size (by name or given inline)."""

    minuend: str | SensorPart
    subtrahend: str | SensorPart
    per_step: bool = False


@dataclass(frozen=True)
class SiteEulerPart:
    """The orientation of a site as Euler angles (a, b, c) [rad], R = Rx(a) Ry(b) Rz(c)."""

    site: str
    per_step: bool = False


Part = SensorPart | DifferencePart | SiteEulerPart


def sensor(name: str, dim: int, per_step: bool = False) -> SensorPart:
    """One sensor of dimension `dim`."""
    return SensorPart((name,), (dim,), per_step)


def sensors(names: Sequence[str], dim: int, per_step: bool = False) -> SensorPart:
    """Several sensors of the same dimension, concatenated in the given order."""
    return SensorPart(tuple(names), (dim,) * len(names), per_step)


class ObservationBuilder:
    """The gather plan of an ordered list of named parts over a compiled model.

    Args:
        model: the compiled model (sensor addresses and site ids are resolved here, once).
        parts: every declared part by name (robot's and task's).
        order: the names of the parts the observation lists, in order.
        dt: the control step [s] that `per_step` parts are multiplied by.
    """

    def __init__(self, model: mujoco.MjModel, parts: Mapping[str, Part], order: Sequence[str], dt: float) -> None:
        missing = [name for name in order if name not in parts]
        if missing:
            raise ValueError(f"observation parts {missing} are not declared; declared: {sorted(parts)}")
        self._model = model
        self.slices: dict[str, slice] = {}
        index: list[int] = []
        scale: list[float] = []
        self._differences: list[tuple[slice, slice]] = []
        self._eulers: list[tuple[slice, int]] = []
        pending: list[tuple[slice, SensorPart | str]] = []
        for name in order:
            part, start = parts[name], len(index)
            if isinstance(part, SensorPart):
                index += self._addresses(part)
            elif isinstance(part, DifferencePart):
                minuend = self._resolve(part.minuend, parts)
                index += self._addresses(minuend)
                pending.append((slice(start, len(index)), part.subtrahend))
            elif isinstance(part, SiteEulerPart):
                index += [0, 0, 0]  # placeholders, overwritten every step
                self._eulers.append((slice(start, start + 3), model.site(part.site).id))
            else:
                raise TypeError(f"observation part {name!r} has unknown type {type(part).__name__}")
            self.slices[name] = slice(start, len(index))
            scale += [dt if part.per_step else 1.0] * (len(index) - start)
        self.size = len(index)
        for target, subtrahend in pending:  # subtrahends not in the observation go to scratch entries
            if isinstance(subtrahend, str) and subtrahend in self.slices:
                source = self.slices[subtrahend]
            else:
                start = len(index)
                index += self._addresses(self._resolve(subtrahend, parts))
                source = slice(start, len(index))
            if source.stop - source.start != target.stop - target.start:
                raise ValueError(f"difference of parts of sizes {target.stop - target.start} and "
                                 f"{source.stop - source.start}")
            self._differences.append((target, source))
        self._index = np.array(index, dtype=np.intp)
        self._scale = np.array(scale)
        self._scaled = bool((self._scale != 1.0).any())

    def _resolve(self, part: str | SensorPart, parts: Mapping[str, Part]) -> SensorPart:
        resolved = parts.get(part) if isinstance(part, str) else part
        if not isinstance(resolved, SensorPart):
            raise ValueError(f"a difference needs sensor parts, got {part!r}")
        return resolved

    def _addresses(self, part: SensorPart) -> list[int]:
        addresses: list[int] = []
        for name, dim in zip(part.sensors, part.dims):
            s = self._model.sensor(name)
            if s.dim[0] != dim:
                raise ValueError(f"sensor {name!r} has dimension {s.dim[0]}, expected {dim}")
            addresses += range(s.adr[0], s.adr[0] + dim)
        return addresses

    def __call__(self, data: mujoco.MjData) -> np.ndarray:
        """The observation vector (a new array) from the current sensor values."""
        values = data.sensordata.take(self._index)
        for target, source in self._differences:
            values[target] -= values[source]
        for target, site in self._eulers:
            values[target] = euler_xyz_from_matrix(data.site_xmat[site].tolist())
        obs = values[: self.size]
        if self._scaled:
            obs *= self._scale
        return obs
