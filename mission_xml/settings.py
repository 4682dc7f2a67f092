"""What a mission is built from besides the world: the settings the generator reads.

The harness passes its ``mission`` config section (:class:`harness.config.MissionConfig`); any
object with these attributes will do, so the generator does not depend on the harness's config.
"""

from __future__ import annotations

from typing import Protocol


class MissionSettings(Protocol):
    world: str                 # built: the town drawn from the data; file: a saved map
    world_file: str | None     # FileWorldGenerator src for world: file
    time_limit_ms: int         # ServerQuitFromTimeUp
    ms_per_tick: int           # ModSettings/MsPerTick
    start_yaw: float
    placement: str             # every_item | one_per_type | authors_exact (mission_xml.placement)
    terrain: str | None        # authors | none | None (authors in a file world, none in a built one)
    video_width: int
    video_height: int


class MissionSettingsError(ValueError):
    """The settings cannot make a mission (the message names the ``mission.`` key)."""
