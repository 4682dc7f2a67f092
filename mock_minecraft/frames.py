"""The video frames MalmoEnv sends: width x height x depth bytes per the mission's VideoProducer.

The mock renders nothing: every frame is black (all zero bytes), of the exact size Malmo's client
expects, so clients that reshape or display frames work unchanged. A non-empty frame also matters
to the protocol: Malmo's Python client re-sends a Step while the frame it gets back is empty.
"""

from __future__ import annotations

import struct


class BlackFrames:
    """Frames of one VideoProducer; the bytes (and their length prefix) are built once."""

    def __init__(self, width: int, height: int, depth: int):
        self.size = max(width, 0) * max(height, 0) * depth
        self.frame = bytes(self.size)
        self.message = struct.pack("!I", self.size) + self.frame
