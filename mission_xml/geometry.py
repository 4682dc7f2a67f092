"""The heights everything is drawn at, and the agent's observation boxes.

The ground's top block is at ``FLOOR_Y`` (3); the agent's feet, dropped items and blocks standing
on the ground are at ``GROUND_Y`` (4), the y the agent teleports to (``tp x 4 z``). Malmo's
ObservationFromGrid reports blocks relative to the agent's floored feet position, so from the
ground ``block_obs`` sees y = 3..5: a block drawn higher than ``GROUND_Y + BLOCK_OBS_MAX[1]``
could not be seen by an agent walking the town.
"""

from __future__ import annotations

FLOOR_Y = 3
GROUND_Y = FLOOR_Y + 1

#: ObservationFromNearbyEntities ``Range name="item_obs"`` half-widths (x, y, z).
ITEM_OBS_RANGE = (3, 1, 3)
#: ObservationFromGrid ``Grid name="block_obs"`` corners relative to the agent (x, y, z).
BLOCK_OBS_MIN = (-3, -1, -3)
BLOCK_OBS_MAX = (3, 1, 3)

#: The highest y an agent on the ground sees in ``block_obs``.
TOP_VISIBLE_Y = GROUND_Y + BLOCK_OBS_MAX[1]

#: Items are drawn this many blocks in from the edges of their location's rectangle (the authors').
INTERIOR_MARGIN = 3

#: Teleporting agents' missions also carry wider ranges, ``item_look`` and ``block_look``, this
#: many blocks each way around the body (the grid's y as ``block_obs``'s), from which the agent
#: cuts what its walker would see along the next stretch (``harness.agent.views``); ``item_look``
#: reaches ``LOOK_UP`` blocks up and down, so that it shows items still falling or pushed up.
LOOK_AROUND = 8
LOOK_UP = 4
ITEM_LOOK = "item_look"
BLOCK_LOOK = "block_look"
