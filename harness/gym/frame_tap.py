"""The latest video frame of a mission, taken from the client's recorder hook.

:class:`~harness.malmo.client.MalmoEnvClient` hands every reply (frame included) to its
``recorder``; this tap keeps the newest non-empty frame and passes everything on to a real
:class:`~harness.malmo.record.Recorder` when one is given, so the env records as the harness does.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from harness.malmo.record import Recorder


class FrameTap:
    """Recorder-shaped: ``mission``, ``step`` and ``mission_end`` as the client calls them."""

    def __init__(self, recorder: "Recorder | None" = None):
        self.recorder = recorder
        self.frame = b""       # the newest non-empty frame
        self.fresh = False     # whether the last reply brought one

    def _take(self, frame: bytes) -> None:
        self.fresh = bool(frame)
        if frame:
            self.frame = frame

    def mission(self, xml: str, token: str, address: str, first: str, frame: bytes = b"") -> None:
        self.frame = b""
        self._take(frame)
        if self.recorder is not None:
            self.recorder.mission(xml, token, address, first, frame)

    def step(self, commands: Sequence[str], info: str, reward: float, done: bool, sent: bool,
             frame: bytes = b"") -> None:
        self._take(frame)
        if self.recorder is not None:
            self.recorder.step(commands, info, reward, done, sent, frame)

    def mission_end(self, reason: str) -> None:
        if self.recorder is not None:
            self.recorder.mission_end(reason)
