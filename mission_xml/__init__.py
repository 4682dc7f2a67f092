"""Malmo 0.37 mission XML for the town map.

``build_mission`` writes one plan run's ``<Mission>`` (validated against Malmo's Mission.xsd);
``item_placements`` says where every item lies in it; ``agent_start`` and ``exit_markers`` are
where a trial's first mission starts and where every mission ends.
"""

from clt_world.mission_terms import GROUND_Y
from mission_xml.agent_start import agent_start, start_position
from mission_xml.build import build_mission, mission_summary
from mission_xml.exits import ExitMarker, exit_markers
from mission_xml.placement import Placed, item_placements
from mission_xml.settings import MissionSettings, MissionSettingsError
from mission_xml.skips import Skipped, skipped_items
from mission_xml.validate import MissionInvalid, validate_mission

__all__ = ["build_mission", "mission_summary", "validate_mission", "MissionInvalid", "item_placements",
           "Placed", "agent_start", "start_position", "exit_markers", "ExitMarker", "GROUND_Y",
           "skipped_items", "Skipped", "MissionSettings", "MissionSettingsError"]
