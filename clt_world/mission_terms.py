"""The terms the mission generator (``mission_xml``) writes and the agent (``harness.agent``) reads:
Malmo's namespace, the heights the town is drawn at, and the names of the observation ranges.

The ground's top block is at ``FLOOR_Y`` (3); the agent's feet, dropped items and blocks standing
on the ground are at ``GROUND_Y`` (4), the y the agent teleports to (``tp x 4 z``).

The extents below are what the generator writes into a mission. The agent does not take them
from here: it reads every range it needs from the mission it runs
(:mod:`harness.malmo.mission_ranges`), as a Malmo agent is given its mission's XML. Malmo's
ObservationFromGrid reports blocks relative to the agent's floored feet position, so from the
ground ``block_obs`` sees y = 3..5.
"""

from __future__ import annotations

MALMO_NS = "http://ProjectMalmo.microsoft.com"

FLOOR_Y = 3
GROUND_Y = FLOOR_Y + 1

#: ObservationFromNearbyEntities ``Range`` of the items near the agent, and its half-widths (x, y, z).
ITEM_OBS = "item_obs"
ITEM_OBS_RANGE = (3, 1, 3)
#: ObservationFromGrid ``Grid`` of the blocks around the agent, and its corners relative to it (x, y, z).
BLOCK_OBS = "block_obs"
BLOCK_OBS_MIN = (-3, -1, -3)
BLOCK_OBS_MAX = (3, 1, 3)

#: Teleporting agents' missions also carry wider ranges, ``item_look`` and ``block_look``, this
#: many blocks each way around the body (the grid's y as ``block_obs``'s), from which the agent
#: cuts what its walker would see along the next stretch (``harness.agent.views``); ``item_look``
#: reaches ``LOOK_UP`` blocks up and down, so that it shows items still falling or pushed up.
ITEM_LOOK = "item_look"
BLOCK_LOOK = "block_look"
LOOK_AROUND = 8
LOOK_UP = 4
