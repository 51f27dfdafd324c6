"""Atomic checkpoints: torch.save to a temporary file in the same folder, then os.replace.

A checkpoint is a pickle (torch.load with weights_only=False): load only checkpoints you trust.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import torch

from zarm_envs.trainer.errors import CheckpointError

FORMAT_VERSION = 1
CHECKPOINT_NAME = "checkpoint.pt"


def save(path: str | Path, payload: dict[str, Any]) -> None:
    """Write ``payload`` to ``path`` atomically (a crash leaves the previous checkpoint intact)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    torch.save({"format_version": FORMAT_VERSION, **payload}, tmp)
    os.replace(tmp, path)


def resolve(path: str | Path) -> Path:
    """A checkpoint file, given either the file or its run folder."""
    path = Path(path)
    if path.is_dir():
        path = path / CHECKPOINT_NAME
    if not path.is_file():
        raise CheckpointError(f"no checkpoint at {str(path)!r} (give a run folder holding {CHECKPOINT_NAME} or the file)")
    return path


def load(path: str | Path, map_location: str = "cpu") -> dict[str, Any]:
    """Read a checkpoint written by ``save`` (``path`` may be the run folder)."""
    path = resolve(path)
    try:
        payload = torch.load(path, map_location=map_location, weights_only=False)
    except Exception as exc:
        raise CheckpointError(f"cannot read checkpoint {str(path)!r}: {exc}") from exc
    if not isinstance(payload, dict) or payload.get("format_version") != FORMAT_VERSION:
        raise CheckpointError(f"{str(path)!r} is not a zarm-train checkpoint of format {FORMAT_VERSION}")
    return payload
