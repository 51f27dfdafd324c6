"""The trainer's one Ctrl-C handler: the first SIGINT asks the run to stop at a safe point, a second aborts."""

from __future__ import annotations

import signal
from types import FrameType
from typing import Any


class StopOnCtrlC:
    """While active (``with StopOnCtrlC() as stop:``), the first SIGINT only sets ``stop.requested``.

    Args:
        message: Printed at the first Ctrl-C (what the run will do before it stops).
    """

    def __init__(self, message: str = "Ctrl-C: finishing this cycle, then saving a checkpoint (Ctrl-C again to "
                                      "abort)") -> None:
        self.message = message
        self.requested = False
        self._previous: Any = None

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        print(f"\n{self.message}", flush=True)

    def __enter__(self) -> StopOnCtrlC:  # noqa: PYI034  (Self needs Python 3.11)
        try:
            self._previous = signal.signal(signal.SIGINT, self._handle)
        except ValueError:  # not the main thread: leave signals alone
            self._previous = None
        return self

    def __exit__(self, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
